# Box Lift (HumanoidMimicGen LMBoxLift): walk to a table 2 m ahead and lift a box off it with
# both palms.
# Published: factory_ergo_table at (2.0 +- 0.02, +-0.02), yaw 180 +- 3.6; cardbox_a1_gripridge
# (scale 0.7, density 1, friction (2, 1, 1)) on the table at table + (U[-0.26, -0.24], +-0.02)
# in world axes, yaw 90 +- 1.8; robot at the origin; success = box not touching the table AND
# box z >= table top + 0.10 AND a hand within 0.4 m of the box origin.
# Chosen (not published): table 0.7 x 1.2 m, top at 0.72 m (the factory table shared by
# box_lift, drill_lift, drill_pnp and drill_lift_obstacle); box 0.30 x 0.25 x 0.20 m (0.30 m
# between the palms), 1.5 kg, origin at its centre.
# Differences: rubber palms with adhesion instead of Dex3 hands; the origin is the box centre,
# so "bottom 10 cm above the top" is origin >= 0.20 m above the top.
name: box_lift
description: Lift the box from the table with both hands.
prompts:
  - Lift up the box.
  - Lift the box from the table.
  - Pick up the box on the table with both hands.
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
objects:
  - name: box
    # On the table's near half: table + (U[-0.26, -0.24], +-0.02) in world axes, yaw 90 +- 1.8.
    placement: {relative_to: table/top, pos: [-0.25, 0.0, 0.1005], yaw_deg: 90.0}
    randomize: {x: [-0.01, 0.01], y: [-0.02, 0.02], yaw_deg: [-1.8, 1.8]}
    mass: 1.5
    friction: [2.0, 0.03, 0.0001]
    # Torsional friction (condim 4, 0.03 m): held between two palms, the box does not pivot.
    condim: 4
    geoms:
      - {name: body, type: box, size: [0.15, 0.125, 0.1], rgba: [0.76, 0.6, 0.42, 1]}
    sites:
      - {name: bottom, pos: [0.0, 0.0, -0.1]}
skills:
  - name: lift_box
    end_effectors: [left_palm, right_palm]
    object: box
success:
  predicate:
    all:
      - not: {contact: {a: box, b: table}}
      - height: {body: box, above: table/top, min: 0.20}
      - near_hand: {body: box, max_dist: 0.4}
# Constructed states (world coordinates of the nominal layout; the robot starts at the origin).
examples:
  - name: lifted_in_front_of_robot
    success: true
    robot: {pos: [1.2, 0.0], joints: {left_shoulder_pitch_joint: 0.1, right_shoulder_pitch_joint: 0.1, left_shoulder_roll_joint: 0.0, right_shoulder_roll_joint: 0.0, left_elbow_joint: -0.1, right_elbow_joint: -0.1}}  # forearms level, hands out front
    objects: {box: {pos: [1.7, 0.0, 1.0], yaw_deg: 90.0}}
  - name: resting_on_table  # 0.5 mm into the top: touching, not lifted
    success: false
    objects: {box: {pos: [1.75, 0.0, 0.8195], yaw_deg: 90.0}}
  - name: lifted_no_hand_near  # robot still at the start, 1.5 m away
    success: false
    objects: {box: {pos: [1.75, 0.0, 1.0], yaw_deg: 90.0}}
  - name: lifted_too_little  # bottom 8 cm above the top
    success: false
    robot: {pos: [1.2, 0.0]}
    objects: {box: {pos: [1.7, 0.0, 0.90], yaw_deg: 90.0}}
# Scripted source demonstration (pipeline/task/demo.py), poses in the box's frame (yaw 90:
# local +x points to world +y, local +y to world -x, toward the robot's start). The hands rise
# beside the box first so they do not catch the table edge, then close on its sides.
demo:
  steps:
    - {label: approach, walk_to: {object: box, pos: [0.0, 0.42], yaw_deg: -90.0}}
    # Palms face the box sides, fingers pointing forward (-90 deg about z in the box frame).
    - {label: raise, reach: {object: box, palms: {left_palm: [0.30, 0.22, 0.10], right_palm: [-0.30, 0.22, 0.10]}}}
    - {label: pre_contact, reach: {object: box, palms: {left_palm: [0.26, 0.0, 0.10], right_palm: [-0.26, 0.0, 0.10]}}}
    - {label: lower, reach: {object: box, palms: {left_palm: [0.26, 0.0, 0.0], right_palm: [-0.26, 0.0, 0.0]},
                             orient: {left_palm: [0.0, 0.0, -90.0], right_palm: [0.0, 0.0, -90.0]}, tolerance: 0.04}}
    - {label: contact, reach: {object: box, palms: {left_palm: [0.17, 0.0, 0.0], right_palm: [-0.17, 0.0, 0.0]},
                               orient: {left_palm: [0.0, 0.0, -90.0], right_palm: [0.0, 0.0, -90.0]}, tolerance: 0.04}}
    - {label: grasp, grasp: {left: 1.0, right: 1.0}}
    - {label: lift, move: {palms: {left_palm: [0.0, 0.0, 0.25], right_palm: [0.0, 0.0, 0.25]}}}
    - {label: hold, hold: 1.0}
