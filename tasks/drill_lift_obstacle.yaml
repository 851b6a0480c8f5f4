# Drill Lift Obstacle (HumanoidMimicGen LMDrillLiftObstacle; paper LMDrillLiftObstacleBi):
# walk around a shelf standing in the way and pick up the drill from the left end of a table.
# Published: as drill_lift (table at (2.0 +- 0.02, +-0.02), yaw 180 +- 3.6; same success), but
# the drill at table + (U[-0.28, -0.24], U[0.45, 0.50]), yaw +-9, and an obstacle shelf_a12
# (scale 0.7, static) at (0.7 +- 0.02, +-0.1), yaw 180 +- 3.6, between robot and table; robot
# at the origin.
# Table (factory_ergo_table; size not published): 0.7 x 1.2 m, top at 0.72 m, as in box_lift.
# Drill (powerdrill_b01; size and mass not published): a 1.3 kg composite rigid body, origin at
# the centre of its 4.5 x 4 x 12 cm handle; battery 11 x 8 x 6 cm
# below, motor cylinder (r 3.5 cm, 18 cm long, along +x) above, chuck in front; 25 cm tall,
# bottom 0.12 m below the origin, stands upright on its battery.
# Obstacle (shelf_a12 at scale 0.7; size not published): an open steel rack, the scale-1 rack
# of pick_drill_from_holder (0.45 x 0.90 x 1.70 m, boards at 0.10, 0.75, 1.20, 1.65 m) scaled
# by 0.7: 0.315 x 0.63 x 1.19 m.
# Differences: as drill_lift (bottom clearance reading of the height term, palm grasp from the
# top of the motor, right palm only, stiff drill contacts with torsional friction).
name: drill_lift_obstacle
description: Walk around the shelf and pick up the drill from the table with the right hand.
prompts:
  - Pick up the drill.
  - Go around the shelf and lift the drill from the table.
horizon_s: 25.0
robot:
  pos: [0.0, 0.0]
  yaw_deg: 0.0
fixtures:
  - name: table
    placement: {pos: [2.0, 0.0, 0.0], yaw_deg: 180.0}
    randomize: {x: [-0.02, 0.02], y: [-0.02, 0.02], yaw_deg: [-3.6, 3.6]}
    friction: [1.0, 0.005, 0.0001]
    geoms:
      - {name: top, type: box, size: [0.35, 0.6, 0.02], pos: [0.0, 0.0, 0.70], rgba: [0.55, 0.45, 0.35, 1]}
      - {name: leg_fl, type: box, size: [0.025, 0.025, 0.34], pos: [0.31, 0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_fr, type: box, size: [0.025, 0.025, 0.34], pos: [0.31, -0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_bl, type: box, size: [0.025, 0.025, 0.34], pos: [-0.31, 0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_br, type: box, size: [0.025, 0.025, 0.34], pos: [-0.31, -0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
    sites:
      - {name: top, pos: [0.0, 0.0, 0.72]}
  - name: obstacle
    placement: {pos: [0.7, 0.0, 0.0], yaw_deg: 180.0}
    randomize: {x: [-0.02, 0.02], y: [-0.1, 0.1], yaw_deg: [-3.6, 3.6]}
    geoms:
      - {name: post_fl, type: box, size: [0.014, 0.014, 0.595], pos: [0.1435, 0.301, 0.595], rgba: [0.35, 0.4, 0.5, 1]}
      - {name: post_fr, type: box, size: [0.014, 0.014, 0.595], pos: [0.1435, -0.301, 0.595], rgba: [0.35, 0.4, 0.5, 1]}
      - {name: post_bl, type: box, size: [0.014, 0.014, 0.595], pos: [-0.1435, 0.301, 0.595], rgba: [0.35, 0.4, 0.5, 1]}
      - {name: post_br, type: box, size: [0.014, 0.014, 0.595], pos: [-0.1435, -0.301, 0.595], rgba: [0.35, 0.4, 0.5, 1]}
      - {name: board_0, type: box, size: [0.1575, 0.315, 0.007], pos: [0.0, 0.0, 0.063], rgba: [0.6, 0.6, 0.62, 1]}
      - {name: board_1, type: box, size: [0.1575, 0.315, 0.007], pos: [0.0, 0.0, 0.518], rgba: [0.6, 0.6, 0.62, 1]}
      - {name: board_2, type: box, size: [0.1575, 0.315, 0.007], pos: [0.0, 0.0, 0.833], rgba: [0.6, 0.6, 0.62, 1]}
      - {name: board_3, type: box, size: [0.1575, 0.315, 0.007], pos: [0.0, 0.0, 1.148], rgba: [0.6, 0.6, 0.62, 1]}
objects:
  - name: drill
    # table + (U[-0.28, -0.24], U[0.45, 0.50]) in world axes; bottom 0.5 mm above the top.
    placement: {relative_to: table/top, pos: [-0.26, 0.475, 0.1205], yaw_deg: 0.0}
    randomize: {x: [-0.02, 0.02], y: [-0.025, 0.025], yaw_deg: [-9.0, 9.0]}
    mass: 1.3
    friction: [1.0, 0.005, 0.0001]
    # Stiff contacts, as in drill_lift (priority 1: used against the palm and the table): a
    # drill hanging from one palm contact would otherwise creep over it and tilt away.
    solimp: [0.99, 0.999, 0.001, 0.5, 2.0]
    # Torsional friction (condim 4, 5 mm): without it the drill spins freely under the single
    # fingertip contact and, tilted, rolls around the motor (measured: the contact walked 6 cm
    # in 6 s of holding still; with it 1 cm).
    condim: 4
    geoms:
      - {name: handle, type: box, size: [0.0225, 0.02, 0.06], rgba: [0.15, 0.15, 0.15, 1], priority: 1}
      - {name: battery, type: box, size: [0.055, 0.04, 0.03], pos: [0.005, 0.0, -0.09], rgba: [0.1, 0.1, 0.1, 1], priority: 1}
      - {name: motor, type: cylinder, size: [0.035, 0.09], pos: [0.04, 0.0, 0.095], euler_deg: [0.0, 90.0, 0.0], rgba: [0.95, 0.55, 0.1, 1], priority: 1}
      - {name: chuck, type: cylinder, size: [0.015, 0.025], pos: [0.155, 0.0, 0.095], euler_deg: [0.0, 90.0, 0.0], rgba: [0.55, 0.55, 0.55, 1], priority: 1}
    sites:
      - {name: bottom, pos: [0.0, 0.0, -0.12]}
      - {name: tip, pos: [0.18, 0.0, 0.095]}
skills:
  - name: lift_drill
    end_effectors: [right_palm]
    object: drill
success:
  predicate:
    all:
      - not: {contact: {a: drill, b: table}}
      - height: {body: drill, above: table/top, min: 0.22}
      - grasped: {body: drill}
# Constructed states (world coordinates of the nominal layout; the robot starts at the origin).
examples:
  - name: held_above_table
    success: true
    robot: {pos: [1.3, 0.6], joints: {right_shoulder_pitch_joint: -0.5, right_shoulder_roll_joint: 0.0, right_elbow_joint: -0.1}}  # forearm level
    objects: {drill: {relative_to: right_palm, pos: [0.0, 0.0, 0.0]}}
  - name: on_table  # bottom 0.5 mm into the top
    success: false
    objects: {drill: {pos: [1.74, 0.475, 0.8395]}}
  - name: lifted_not_grasped
    success: false
    objects: {drill: {pos: [1.74, 0.475, 1.0]}}
  - name: grasped_too_low  # bottom 4 cm above the top
    success: false
    robot: {pos: [1.3, 0.6]}
    objects: {drill: {relative_to: right_palm, pos: [0.0, 0.0, 0.0]}}
# Scripted source demonstration (pipeline/task/demo.py). The detour waypoints are in the
# obstacle's frame (yaw 180 +- 3.6: local +x points to world -x, local +y to world -y), so they
# follow its sampled y; the grasp is drill_lift's (poses in the drill's frame, see there).
# The walk is a proportional velocity command (sideways at most 0.15 m/s against 0.3 m/s
# forward), so a diagonal goal would cut the corner into the shelf: first sideways, left of
# the shelf, then forward past it, then to the stance at the table's left end.
demo:
  steps:
    # World ~(0.10, 0.80): 0.8 m left of the shelf's centre line, the right hand (0.2 m right of
    # the pelvis) 0.27 m clear of its left posts (0.33 m); 0.44 m before the shelf's front (x
    # 0.54), as the walk overshoots forward by up to ~0.1 m and a thigh caught its middle board
    # from 0.3 m.
    - {label: detour, walk_to: {object: obstacle, pos: [0.60, -0.80], yaw_deg: 180.0}}
    # World ~(1.00, 0.80): past the shelf's back (x 0.86), still left of it.
    - {label: detour, walk_to: {object: obstacle, pos: [-0.30, -0.80], yaw_deg: 180.0}}
    # Aimed 0.40 m behind the drill, 0.14 m to its left; this short last walk overshoots by
    # ~3-5 cm, so the source stands ~0.37 m behind it (drill_lift's stance 3 cm further back).
    # At the table's left end a sampled table yaw brings the edge up to 4 cm closer than at its
    # middle, and the right thigh is beside the table's leg: aimed at 0.37 the source stood at
    # 0.344 and 3 of 20 generated walks put the thigh into the leg (18/20 accepted aimed at 0.40,
    # 13/20 at 0.37).
    - {label: approach, walk_to: {object: drill, pos: [-0.40, 0.14], yaw_deg: 0.0}}
    # Above and behind the drill first, so the hand never sweeps through it.
    - {label: raise, reach: {object: drill, palms: {right_palm: [-0.111, -0.06, 0.311]}, orient: {right_palm: [0.0, 60.0, 0.0]}, tolerance: 0.04}}
    - {label: pre_contact, reach: {object: drill, palms: {right_palm: [-0.011, -0.02, 0.261]}, orient: {right_palm: [0.0, 60.0, 0.0]}}}
    # The target is 2.5 cm inside the motor: the fingertip is stopped on it and presses, and a
    # replay that falls short of the source still touches.
    - {label: contact, reach: {object: drill, palms: {right_palm: [-0.011, -0.02, 0.201]}, orient: {right_palm: [0.0, 60.0, 0.0]}, tolerance: 0.02}}
    - {label: grasp, grasp: {right: 1.0}}
    # Up 17 cm and 10 cm back toward the body: the drill origin must rise 10 cm (it ends ~12 cm
    # up); straight up at arm's length is out of reach.
    - {label: lift, move: {palms: {right_palm: [-0.10, 0.0, 0.17]}}}
    - {label: hold, hold: 1.0}
