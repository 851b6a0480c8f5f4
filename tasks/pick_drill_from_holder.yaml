# Pick Drill From Holder (HumanoidMimicGen LMPickDrillFromHolder = ...StandingEasyFar): walk
# to a drill standing in a holder at standing height and lift it out with the right palm.
# Published: shelf_a12 (scale 1, static) at (1.35 +- 0.02, +-0.02), yaw 90 +- 1.8;
# powerdrill_holder (static, friction (1e-4, 5e-3, 1e-4)) at shelf spawn 1 + (-0.75, +-0.02),
# z offset +0.05 (about 0.8 m), yaw 90; powerdrill_b01 scaled (0.8, 1.0, 1.5) (narrower,
# taller "for easier grasping at standing height"), friction (1, 5e-3, 1e-4), at holder origin
# + (-0.14, -0.055, -0.24), yaw 0; robot at x -0.5, y 0, yaw 0 on every reset; success =
# drill not touching the holder AND IsGrasped(drill), no height term.
# Chosen (not published): the rack (shelf_a12 at scale 1) is an open steel rack 0.45 x 0.90 x
# 1.70 m with boards (top surfaces) at 0.10, 0.75, 1.20, 1.65 m and sites level_0..3 (spawn 1
# = 0.75 m, so the holder origin is at 0.80 m). The holder is a floor stand: a 0.8 m back
# plate (its top edge is the holder origin) with a dock plate at 0.56 m in front of it and
# 3 cm side lips around the battery. The drill is the drill of drill_lift scaled like the
# published one: handle 3.6 x 4 x 18 cm, battery 8.8 x 8 x 9 cm, motor cylinder r 3.5 cm
# (radius kept) 14.4 cm long, 35 cm tall, 1.3 kg, origin at the handle centre (bottom
# 0.18 m below). Its bottom sits at holder - 0.24 m = 0.56 m (handle 0.65-0.83 m).
# Differences: the published offset (-0.14, -0.055, -0.24) is applied to the drill's bottom
# (its origin is 0.18 m higher); the holder's near-zero friction has no effect (the drill's
# geoms have contact priority, so its 1.0 is used, as MuJoCo's max rule does in the published
# scene); rubber right palm holding the drill from the top of the motor (see the demo); stiff
# drill contacts with torsional friction.
name: pick_drill_from_holder
description: Take the drill out of its holder with the right hand.
prompts:
  - Pick up the drill from the holder at standing height.
  - Lift the drill out of the holder.
horizon_s: 25.0
robot:
  pos: [-0.5, 0.0]
  yaw_deg: 0.0
fixtures:
  - name: shelf
    placement: {pos: [1.35, 0.0, 0.0], yaw_deg: 90.0}
    randomize: {x: [-0.02, 0.02], y: [-0.02, 0.02], yaw_deg: [-1.8, 1.8]}
    friction: [1.0, 0.005, 0.0001]
    geoms:
      - {name: post_fl, type: box, size: [0.02, 0.02, 0.85], pos: [0.205, 0.43, 0.85], rgba: [0.35, 0.4, 0.5, 1]}
      - {name: post_fr, type: box, size: [0.02, 0.02, 0.85], pos: [0.205, -0.43, 0.85], rgba: [0.35, 0.4, 0.5, 1]}
      - {name: post_bl, type: box, size: [0.02, 0.02, 0.85], pos: [-0.205, 0.43, 0.85], rgba: [0.35, 0.4, 0.5, 1]}
      - {name: post_br, type: box, size: [0.02, 0.02, 0.85], pos: [-0.205, -0.43, 0.85], rgba: [0.35, 0.4, 0.5, 1]}
      - {name: board_0, type: box, size: [0.225, 0.45, 0.01], pos: [0.0, 0.0, 0.09], rgba: [0.6, 0.6, 0.62, 1]}
      - {name: board_1, type: box, size: [0.225, 0.45, 0.01], pos: [0.0, 0.0, 0.74], rgba: [0.6, 0.6, 0.62, 1]}
      - {name: board_2, type: box, size: [0.225, 0.45, 0.01], pos: [0.0, 0.0, 1.19], rgba: [0.6, 0.6, 0.62, 1]}
      - {name: board_3, type: box, size: [0.225, 0.45, 0.01], pos: [0.0, 0.0, 1.64], rgba: [0.6, 0.6, 0.62, 1]}
    sites:
      - {name: level_0, pos: [0.0, 0.0, 0.10]}
      - {name: level_1, pos: [0.0, 0.0, 0.75]}
      - {name: level_2, pos: [0.0, 0.0, 1.20]}
      - {name: level_3, pos: [0.0, 0.0, 1.65]}
  - name: holder
    # Shelf spawn 1 + (-0.75, +-0.02), 0.05 m above it, yaw 90. Local axes: +x is world +y,
    # +y is world -x (towards the robot); the drill stands at local (-0.055, 0.14).
    placement: {relative_to: shelf/level_1, pos: [-0.75, 0.0, 0.05], yaw_deg: 90.0}
    randomize: {y: [-0.02, 0.02]}
    friction: [0.0001, 0.005, 0.0001]
    geoms:
      - {name: back, type: box, size: [0.1, 0.01, 0.40], pos: [-0.055, -0.03, -0.40], rgba: [0.2, 0.2, 0.22, 1]}
      - {name: foot, type: box, size: [0.15, 0.15, 0.01], pos: [-0.055, -0.03, -0.79], rgba: [0.2, 0.2, 0.22, 1]}
      - {name: dock, type: box, size: [0.08, 0.12, 0.01], pos: [-0.055, 0.10, -0.25], rgba: [0.8, 0.3, 0.1, 1]}
      - {name: lip_r, type: box, size: [0.006, 0.06, 0.015], pos: [-0.109, 0.136, -0.225], rgba: [0.8, 0.3, 0.1, 1]}
      - {name: lip_l, type: box, size: [0.006, 0.06, 0.015], pos: [-0.001, 0.136, -0.225], rgba: [0.8, 0.3, 0.1, 1]}
    sites:
      - {name: mount, pos: [0.0, 0.0, 0.0]}
objects:
  - name: drill
    # Holder + (-0.14, -0.055) in world axes, bottom at holder - 0.2395 (0.5 mm above the dock).
    placement: {relative_to: holder/mount, pos: [-0.14, -0.055, -0.0595], yaw_deg: 0.0}
    mass: 1.3
    friction: [1.0, 0.005, 0.0001]
    # Stiff contacts and torsional friction, as in drill_lift (priority 1: used against the palm
    # and the holder): a drill hanging from one palm contact would otherwise creep over it,
    # spin and tilt away.
    solimp: [0.99, 0.999, 0.001, 0.5, 2.0]
    condim: 4
    geoms:
      - {name: handle, type: box, size: [0.018, 0.02, 0.09], rgba: [0.15, 0.15, 0.15, 1], priority: 1}
      - {name: battery, type: box, size: [0.044, 0.04, 0.045], pos: [0.004, 0.0, -0.135], rgba: [0.1, 0.1, 0.1, 1], priority: 1}
      - {name: motor, type: cylinder, size: [0.035, 0.072], pos: [0.032, 0.0, 0.125], euler_deg: [0.0, 90.0, 0.0], rgba: [0.95, 0.55, 0.1, 1], priority: 1}
      - {name: chuck, type: cylinder, size: [0.015, 0.02], pos: [0.124, 0.0, 0.125], euler_deg: [0.0, 90.0, 0.0], rgba: [0.55, 0.55, 0.55, 1], priority: 1}
    sites:
      - {name: bottom, pos: [0.0, 0.0, -0.18]}
      - {name: tip, pos: [0.144, 0.0, 0.125]}
skills:
  - name: pick_drill
    end_effectors: [right_palm]
    object: drill
success:
  predicate:
    all:
      - not: {contact: {a: drill, b: holder}}
      - grasped: {body: drill}
# Constructed states (world coordinates of the nominal layout: holder origin (0.60, 0, 0.80),
# drill origin (0.46, -0.055, 0.7405), dock top at 0.56 m; the robot starts at x -0.5).
examples:
  - name: lifted_in_palm
    success: true
    robot: {pos: [0.0, 0.0]}
    objects: {drill: {relative_to: right_palm, pos: [0.0, 0.0, 0.0]}}
  - name: in_holder
    success: false
  - name: grasped_still_in_holder  # palm on the handle, bottom 0.5 mm into the dock
    success: false
    robot: {pos: [0.224, 0.101], joints: {right_elbow_joint: 0.3}}
    objects: {drill: {pos: [0.46, -0.055, 0.7395]}}
  - name: lifted_not_grasped
    success: false
    objects: {drill: {pos: [0.46, -0.055, 0.85]}}
# Scripted source demonstration (pipeline/task/demo.py), poses in the drill's frame (yaw 0: local
# axes are world axes, +x toward the holder's back plate). As in drill_lift (see there) the
# right fingertip adheres on top of the motor above the centre of mass (x 0.016, 0.9 cm below
# the handle centre, here) and the drill hangs plumb from it; fingers down and 30 deg forward.
# Palm site = tip (0.016, 0, 0.195 = motor top 0.16 + capsule radius 0.035) - (0.035, 0.02,
# -0.061) = (-0.019, -0.02, 0.256). The back plate's top (holder origin, 0.8 m) is 10 cm below
# the motor top, behind the drill: the hand comes from the robot's side, above it.
demo:
  steps:
    # drill_lift's stance: 0.34 m behind the drill, 0.14 m to its left (the hand works in front
    # of the chest). The dock's front edge is then 0.26 m ahead of the pelvis.
    - {label: approach, walk_to: {object: drill, pos: [-0.34, 0.14], yaw_deg: 0.0}}
    # Above and behind the drill first, so the hand never sweeps through it.
    - {label: raise, reach: {object: drill, palms: {right_palm: [-0.119, -0.06, 0.341]}, orient: {right_palm: [0.0, 60.0, 0.0]}, tolerance: 0.04}}
    - {label: pre_contact, reach: {object: drill, palms: {right_palm: [-0.019, -0.02, 0.291]}, orient: {right_palm: [0.0, 60.0, 0.0]}}}
    # The target is 2.5 cm inside the motor: the fingertip is stopped on it and presses, and a
    # replay that falls short of the source still touches.
    - {label: contact, reach: {object: drill, palms: {right_palm: [-0.019, -0.02, 0.231]}, orient: {right_palm: [0.0, 60.0, 0.0]}, tolerance: 0.02}}
    - {label: grasp, grasp: {right: 1.0}}
    # Up 12 cm (the battery clears the 3 cm lips by ~8 cm) and 3 cm back, out of the holder;
    # further back, the hanging battery (0.65-0.74 m high) swings into the hips.
    - {label: lift, move: {palms: {right_palm: [-0.03, 0.0, 0.12]}}}
    - {label: hold, hold: 1.0}
