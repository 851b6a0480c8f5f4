# Box Lift Floor (HumanoidMimicGen LMBoxLiftFloor): walk to a long box lying on the floor 1 m
# ahead, squat, and lift it with both palms.
# Published: no fixtures; longbox_a08 (scale 1.8, density 1, friction (2, 1, 1)) at
# x 1.0 +- 0.02, y +-0.02, yaw 180 +- 3.6, dropped from 0.05 m above its resting height; robot
# at the origin; success = box z > 0.10 AND upright (z-axis z component > 0.8), no grasp term.
# Chosen (not published): box 0.50 x 0.30 x 0.25 m (long axis along x, 0.30 m between the
# palms), 1.2 kg, origin at its centre; stiff contacts and torsional friction (below).
# Differences: the origin is the box centre, so "box z > 0.10" is read as "bottom 10 cm above
# the floor" (origin >= 0.225 m; the published resting origin height is not known); the box
# starts 1 mm above the floor instead of being dropped from 5 cm; rubber palms, not Dex3 hands.
name: box_lift_floor
description: Lift the long box from the floor with both hands.
prompts:
  - Lift up the box.
  - Pick up the box from the floor with both hands.
horizon_s: 25.0
robot:
  pos: [0.0, 0.0]
  yaw_deg: 0.0
objects:
  - name: box
    placement: {pos: [1.0, 0.0, 0.126], yaw_deg: 180.0}
    randomize: {x: [-0.02, 0.02], y: [-0.02, 0.02], yaw_deg: [-3.6, 3.6]}
    mass: 1.2
    friction: [2.0, 0.03, 0.0001]
    # Stiff contacts (priority 1: used against the palms and the floor). With MuJoCo's default
    # impedance the 150 N palm adhesion pulled each hand capsule 6.7 cm into the box within
    # 0.2 s of the grasp; with this one 1.4 mm.
    solimp: [0.99, 0.999, 0.001, 0.5, 2.0]
    # Torsional friction (condim 4, 0.03 m, as box_lift: a rubber palm is a patch, not the
    # capsule's point). The palms hold the box 0.16 m off its centre; on point contacts it
    # swings about the palm axis until its centre hangs below it (measured: tilted 58 deg at
    # the end of the hold with the stiff contacts alone, 14-25 deg with both).
    condim: 4
    geoms:
      - {name: body, type: box, size: [0.25, 0.15, 0.125], rgba: [0.62, 0.5, 0.36, 1], priority: 1}
    sites:
      - {name: bottom, pos: [0.0, 0.0, -0.125]}
skills:
  - name: lift_box
    end_effectors: [left_palm, right_palm]
    object: box
success:
  predicate:
    all:
      - height: {body: box, min: 0.225}
      - upright: {body: box, min_cos: 0.8}
# Constructed states (world coordinates of the nominal layout).
examples:
  - name: lifted_level
    success: true
    objects: {box: {pos: [0.5, 0.0, 0.45], yaw_deg: 180.0}}
  - name: lifted_tilted_30_deg  # cos 30 = 0.87 > 0.8
    success: true
    objects: {box: {pos: [0.5, 0.0, 0.45], euler_deg: [30.0, 0.0, 180.0]}}
  - name: on_floor
    success: false
  - name: lifted_7_cm_only
    success: false
    objects: {box: {pos: [0.5, 0.0, 0.195], yaw_deg: 180.0}}
  - name: lifted_tilted_45_deg  # cos 45 = 0.71 < 0.8
    success: false
    objects: {box: {pos: [0.5, 0.0, 0.45], euler_deg: [0.0, 45.0, 180.0]}}
# Scripted source demonstration (pipeline/task/demo.py), poses in the box's frame (yaw 180:
# local +x points to world -x, toward the robot's start; local -y is the robot's left). The
# robot stops with its ankles 0.37 m behind the palms: the squat pitches the pelvis forward
# (stand.hip_hinge) and the knees come forward, so the palms hold the box's near half. The
# lift goes 0.10 m away from the robot (world +x) as it rises: held level, the box's near end
# (0.09 m nearer the robot than the palms) rises past the knees, and a straight lift hit the
# left knee. Its
# tolerance is 6 cm: the arms sag under the box (the controller's QP has no model of the
# hand load), and 0.30 m less 6 cm still leaves the bottom 0.20 m above the floor.
demo:
  steps:
    - {label: approach, walk_to: {object: box, pos: [0.53, 0.0], yaw_deg: 180.0}}
    - {label: pre_contact, reach: {object: box, palms: {left_palm: [0.16, -0.26, 0.20], right_palm: [0.16, 0.26, 0.20]}}}
    - {label: lower, reach: {object: box, palms: {left_palm: [0.16, -0.26, 0.07], right_palm: [0.16, 0.26, 0.07]}, tolerance: 0.04}}
    - {label: contact, reach: {object: box, palms: {left_palm: [0.16, -0.17, 0.07], right_palm: [0.16, 0.17, 0.07]}, tolerance: 0.04}}
    - {label: grasp, grasp: {left: 1.0, right: 1.0}}
    - {label: lift, move: {palms: {left_palm: [0.10, 0.0, 0.30], right_palm: [0.10, 0.0, 0.30]}, tolerance: 0.06}}
    - {label: hold, hold: 1.0}
