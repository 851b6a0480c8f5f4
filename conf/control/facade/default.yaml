# The controller facade later stages drive the robot through (pipeline/control/facade).
walk_to:
  gain_xy: 1.0
  gain_yaw: 1.5
  max_speed: [0.3, 0.15, 0.5]
  min_speed: 0.05
  position_tolerance: 0.05
  yaw_tolerance_deg: 5.0
  settle_s: 0.5
  pelvis_height: 0.75
reach:
  joint_speed: 0.8
  height_speed: 0.12
  min_duration_s: 0.5
  settle_s: 0.6
  tolerance: 0.02
  refine_rounds: 3
  refine_settle_s: 0.4
follow:
  iterations: 8
  max_ik_error: 0.05
  # With the generator's collision checker, an IK solution counts as colliding when the sphere
  # model (inflated by collision.margin, 1 cm) puts a link deeper than this into the world: a
  # shallower overlap is clearance in the real geometry (escalating on a 5-7 mm graze of the
  # board above box_table_to_shelf's place took a squatting set).
  collision_depth: 0.01
  # A tracking step whose palm targets moved less than this (m; rotation-matrix entries too)
  # from those of the solution in use keeps it: a fifth to a third of the steps (the source's
  # holds); from there the IK moves the joints by under 1e-4 rad, a hundredth of the motion
  # noise added to every step.
  resolve_tolerance: 1.0e-4
contact_bodies: [left_wrist_yaw_link, right_wrist_yaw_link, left_wrist_pitch_link, right_wrist_pitch_link,
                 left_wrist_roll_link, right_wrist_roll_link]
carry_contact_bodies: [left_elbow_link, right_elbow_link, left_shoulder_yaw_link, right_shoulder_yaw_link,
                       left_shoulder_roll_link, right_shoulder_roll_link]
