# Drill Lift (HumanoidMimicGen LMDrillLift; paper LMDrillLiftBi): walk to a table 2 m ahead and
# pick the drill up with the right palm.
# Published: factory_ergo_table at (2.0 +- 0.02, +-0.02), yaw 180 +- 3.6; powerdrill_b01
# (scale 1, density 10) on the table at table + (U[-0.28, -0.24], +-0.05) in world axes,
# yaw +-9; robot at the origin; success = drill not touching the table AND drill z >= table
# top + 0.10 AND IsGrasped(drill) by either hand. Release: right arm only (Bi: both arms).
# Table (factory_ergo_table; size not published): 0.7 x 1.2 m, top at 0.72 m, as in box_lift.
# Drill (powerdrill_b01; size and mass not published): a 1.3 kg composite rigid body, origin at
# the centre of its 4.5 x 4 x 12 cm handle; battery 11 x 8 x 6 cm
# below, motor cylinder (r 3.5 cm, 18 cm long, along +x) above, chuck in front; 25 cm tall,
# bottom 0.12 m below the origin, stands upright on its battery.
# Differences: "drill z >= top + 0.10" is read as "drill bottom 10 cm above the top"
# (origin >= 0.22 m above it); grasped = the drill touches a palm (wrist) body, not Dex3
# fingertips; one right-palm skill as in the release (the Bi variant's left arm has no role
# for a one-palm grasp); the palm holds the drill from the top of the motor, suction-style
# (a one-capsule palm cannot hold it by the handle, see demo below); stiff drill contacts.
name: drill_lift
description: Pick up the drill from the table with the right hand.
prompts:
  - Pick up the drill.
  - Lift the drill from the table.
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
    # Stiff contacts (priority 1: used against the palm and the table). With MuJoCo's default
    # impedance the drill, hanging from one palm contact, creeps over it at ~1.5 cm/s and
    # tilts away; with this one it stays upright (measured: tilt cos 0.997 after the lift).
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
# Scripted source demonstration (pipeline/task/demo.py), poses in the drill's frame (yaw 0 +- 9:
# +x points from the robot to the table, along the motor). The right palm holds the drill like a
# suction cup: the fingertip (the end of the palm capsule, 7 cm past the palm site and 2 cm
# toward the palm side) adheres on top of the motor straight above the centre of mass
# (x 0.024), so the drill hangs plumb whatever the wrist does. A palm pressed on the handle
# side cannot hold it: the palm is one capsule whose fingertip end curls 2 cm toward the palm,
# so it touches the flat handle at one point and the drill pivots off it (turned flat on the
# handle, the wrist would hit the motor).
# Hand orientation [0, 60, 0]: fingers pointing down and 30 deg forward. Straight down leaves
# the wrist at its pitch limit and the lift out of reach; flatter, the wrist sags under the
# hanging drill (its joints are the softest in the controller) and the fingertip rolls on the
# motor. Palm site = tip - (0.07 cos 60, 0.02, -0.07 sin 60): (-0.011, -0.02, 0.226) puts the
# tip on the motor top (z 0.165 = top 0.13 + capsule radius 0.035).
demo:
  steps:
    # 0.34 m behind the drill (0.25 m from the table edge, the feet under the top): from
    # further back the lift is out of reach, closer the drill swings into the torso. 0.14 m to
    # the left: the right hand works in front of the chest, which leaves the replayed grasp
    # reachable when a generated walk stops a few centimetres off (12/12 smoke trials, vs 3/6
    # with the shoulder straight behind the drill at 0.10).
    - {label: approach, walk_to: {object: drill, pos: [-0.34, 0.14], yaw_deg: 0.0}}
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
