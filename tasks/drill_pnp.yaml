# Drill PnP 90 (HumanoidMimicGen LMDrillPnP90; paper LMDrillPnP90Bi): pick the drill up from
# the table ahead, turn 90 degrees left and stand it on the other table.
# Published: table_origin = factory_ergo_table at (1.2 +- 0.02, +-0.02), yaw -180;
# table_target = the same model at (+-0.02, 1.2 +- 0.02), yaw -90 (to the robot's left);
# powerdrill_b01 (scale 1) on table_origin at + (U[-0.28, -0.24], +-0.05), yaw +-9; robot at
# the origin; success = IsStatic(drill) (<= 0.002 m/s, <= 0.005 rad/s) AND IsUpright(drill,
# 0.95) AND both hands > 0.10 m from the drill origin AND drill in contact with table_target.
# Table (factory_ergo_table; size not published): 0.7 x 1.2 m, top at 0.72 m, as in box_lift.
# Drill (powerdrill_b01; size and mass not published): a 1.3 kg composite rigid body, origin at
# the centre of its 4.5 x 4 x 12 cm handle (a palm grasps it there); battery 11 x 8 x 6 cm
# below, motor cylinder (r 3.5 cm, 18 cm long, along +x) above, chuck in front; 25 cm tall,
# bottom 0.12 m below the origin, stands upright on its battery.
# Differences: the hands-far term measures from the drill origin at the handle centre (the
# published origin is not known); rubber right palm instead of a Dex3 hand.
name: drill_pnp
description: Pick up the drill from one table and stand it on the table to the left.
prompts:
  - Pick up the drill from one table and place it on the other.
  - Move the drill to the table on your left.
horizon_s: 25.0
robot:
  pos: [0.0, 0.0]
  yaw_deg: 0.0
fixtures:
  - name: table_origin
    placement: {pos: [1.2, 0.0, 0.0], yaw_deg: -180.0}
    randomize: {x: [-0.02, 0.02], y: [-0.02, 0.02]}
    friction: [1.0, 0.005, 0.0001]
    geoms:
      - {name: top, type: box, size: [0.35, 0.6, 0.02], pos: [0.0, 0.0, 0.70], rgba: [0.55, 0.45, 0.35, 1]}
      - {name: leg_fl, type: box, size: [0.025, 0.025, 0.34], pos: [0.31, 0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_fr, type: box, size: [0.025, 0.025, 0.34], pos: [0.31, -0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_bl, type: box, size: [0.025, 0.025, 0.34], pos: [-0.31, 0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_br, type: box, size: [0.025, 0.025, 0.34], pos: [-0.31, -0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
    sites:
      - {name: top, pos: [0.0, 0.0, 0.72]}
  - name: table_target
    placement: {pos: [0.0, 1.2, 0.0], yaw_deg: -90.0}
    randomize: {x: [-0.02, 0.02], y: [-0.02, 0.02]}
    friction: [1.0, 0.005, 0.0001]
    geoms:
      - {name: top, type: box, size: [0.35, 0.6, 0.02], pos: [0.0, 0.0, 0.70], rgba: [0.55, 0.45, 0.35, 1]}
      - {name: leg_fl, type: box, size: [0.025, 0.025, 0.34], pos: [0.31, 0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_fr, type: box, size: [0.025, 0.025, 0.34], pos: [0.31, -0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_bl, type: box, size: [0.025, 0.025, 0.34], pos: [-0.31, 0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_br, type: box, size: [0.025, 0.025, 0.34], pos: [-0.31, -0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
    sites:
      - {name: top, pos: [0.0, 0.0, 0.72]}
objects:
  - name: drill
    # table_origin + (U[-0.28, -0.24], +-0.05) in world axes (world x 0.90-0.98).
    placement: {relative_to: table_origin/top, pos: [-0.26, 0.0, 0.1205], yaw_deg: 0.0}
    randomize: {x: [-0.02, 0.02], y: [-0.05, 0.05], yaw_deg: [-9.0, 9.0]}
    mass: 1.3
    friction: [1.0, 0.005, 0.0001]
    geoms:
      - {name: handle, type: box, size: [0.0225, 0.02, 0.06], rgba: [0.15, 0.15, 0.15, 1]}
      - {name: battery, type: box, size: [0.055, 0.04, 0.03], pos: [0.005, 0.0, -0.09], rgba: [0.1, 0.1, 0.1, 1]}
      - {name: motor, type: cylinder, size: [0.035, 0.09], pos: [0.04, 0.0, 0.095], euler_deg: [0.0, 90.0, 0.0], rgba: [0.95, 0.55, 0.1, 1]}
      - {name: chuck, type: cylinder, size: [0.015, 0.025], pos: [0.155, 0.0, 0.095], euler_deg: [0.0, 90.0, 0.0], rgba: [0.55, 0.55, 0.55, 1]}
    sites:
      - {name: bottom, pos: [0.0, 0.0, -0.12]}
      - {name: tip, pos: [0.18, 0.0, 0.095]}
skills:
  - name: pick_drill
    end_effectors: [right_palm]
    object: drill
  - name: place_drill
    end_effectors: [right_palm]
    object: table_target
    after: [pick_drill]
success:
  predicate:
    all:
      - static: {body: drill}
      - upright: {body: drill, min_cos: 0.95}
      - hands_far: {body: drill, min_dist: 0.10}
      - contact: {a: drill, b: table_target}
# Constructed states (world coordinates of the nominal layout; table_target top at 0.72 m,
# its near edge at y = 0.85). "Placed" puts the drill bottom 1 mm into the top.
examples:
  - name: placed_on_target
    success: true
    objects: {drill: {pos: [0.0, 1.1, 0.839], yaw_deg: 90.0}}
  - name: on_origin_table
    success: false
  - name: placed_still_moving
    success: false
    objects: {drill: {pos: [0.0, 1.1, 0.839], yaw_deg: 90.0, lin_vel: [0.0, 0.05, 0.0]}}
  - name: placed_tilted_25_deg  # cos 25 = 0.91 < 0.95
    success: false
    objects: {drill: {pos: [0.0, 1.1, 0.839], euler_deg: [25.0, 0.0, 90.0]}}
  - name: placed_hand_still_near  # right palm 7 cm from the drill origin
    success: false
    robot: {pos: [0.0, 0.55], yaw_deg: 90.0, joints: {left_shoulder_pitch_joint: 0.1, right_shoulder_pitch_joint: 0.1, left_shoulder_roll_joint: 0.0, right_shoulder_roll_joint: 0.0, left_elbow_joint: -0.1, right_elbow_joint: -0.1}}  # forearms level
    objects: {drill: {pos: [0.156, 0.87, 0.838], yaw_deg: 90.0}}
