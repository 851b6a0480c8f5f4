# Drill Lift (HumanoidMimicGen LMDrillLift; paper LMDrillLiftBi): walk to a table 2 m ahead and
# pick the drill up by its handle with the right palm.
# Published: factory_ergo_table at (2.0 +- 0.02, +-0.02), yaw 180 +- 3.6; powerdrill_b01
# (scale 1, density 10) on the table at table + (U[-0.28, -0.24], +-0.05) in world axes,
# yaw +-9; robot at the origin; success = drill not touching the table AND drill z >= table
# top + 0.10 AND IsGrasped(drill) by either hand. Release: right arm only (Bi: both arms).
# Table (factory_ergo_table; size not published): 0.7 x 1.2 m, top at 0.72 m, as in box_lift.
# Drill (powerdrill_b01; size and mass not published): a 1.3 kg composite rigid body, origin at
# the centre of its 4.5 x 4 x 12 cm handle (a palm grasps it there); battery 11 x 8 x 6 cm
# below, motor cylinder (r 3.5 cm, 18 cm long, along +x) above, chuck in front; 25 cm tall,
# bottom 0.12 m below the origin, stands upright on its battery.
# Differences: "drill z >= top + 0.10" is read as "drill bottom 10 cm above the top"
# (origin >= 0.22 m above it); grasped = the drill touches a palm (wrist) body, not Dex3
# fingertips; one right-palm skill as in the release (the Bi variant's left arm has no role
# for a one-palm grasp of a narrow handle).
name: drill_lift
description: Pick up the drill from the table with the right hand.
prompts:
  - Pick up the drill.
  - Lift the drill from the table by its handle.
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
  - name: drill
    # table + (U[-0.28, -0.24], +-0.05) in world axes; bottom 0.5 mm above the top.
    placement: {relative_to: table/top, pos: [-0.26, 0.0, 0.1205], yaw_deg: 0.0}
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
# "In the palm" places the handle centre at the right palm site, overlapping the palm.
examples:
  - name: held_above_table
    success: true
    robot: {pos: [1.3, 0.0], joints: {right_shoulder_pitch_joint: -0.5, right_shoulder_roll_joint: 0.0, right_elbow_joint: -0.1}}  # forearm level
    objects: {drill: {relative_to: right_palm, pos: [0.0, 0.0, 0.0]}}
  - name: on_table  # bottom 0.5 mm into the top
    success: false
    objects: {drill: {pos: [1.74, 0.0, 0.8395]}}
  - name: lifted_not_grasped
    success: false
    objects: {drill: {pos: [1.74, 0.0, 1.0]}}
  - name: grasped_too_low  # bottom 4 cm above the top
    success: false
    robot: {pos: [1.3, 0.0]}
    objects: {drill: {relative_to: right_palm, pos: [0.0, 0.0, 0.0]}}
