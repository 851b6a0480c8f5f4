# Whole-body IK with placo on the simulated G1 MJCF (pipeline/control/ik).
iterations: 60
# A tracking solve (control.facade.follow: at most follow.iterations from the previous step's
# solution) ends, once its targets have reached their goal, at the first iteration whose step
# is under this in every coordinate (rad, m): 6.5 of 8 iterations on average, solutions within
# 1e-4 of the full 8 (fewer iterations, or no target ramp, changed box_lift_floor's lift
# enough for a hip to touch the box).
tracking_converged_step: 1.0e-4
position_tolerance: 0.01
orientation_tolerance_deg: 8.0
orientation_weight: 0.3
trunk_weight: 1.0e-4
com_margin: 0.02
# Whole-body solutions keep the pelvis inside the range the lower-body controller clips its
# height command to (the same value, not a copy). They also hold the pelvis level and the CoM
# over the feet's midpoint (hard), as that controller does while standing.
pelvis_height_range: ${control.locomotion.stand.pelvis_height_range}
# ... and pitch the pelvis forward with its height as that controller does (stand.hip_hinge).
hip_hinge: ${control.locomotion.stand.hip_hinge}
# A solution with robot links interpenetrating (MuJoCo's contacts) deeper than `depth` is
# solved again with placo's self-collision avoidance on the arm pairs, and rejected if it
# still collides (the next joint set is tried): an arm through the torso jams in physics.
self_collision:
  depth: 0.005
  arm_links: '.*_(shoulder_yaw|elbow|wrist_pitch|wrist_yaw)_link'
  body_links: '(pelvis|torso_link|.*_(hip_roll|hip_yaw|knee)_link)'
  margin: 0.01
  trigger: 0.05
# The legs follow every solution as the standing controller moves them (pelvis at its height
# and orientation, CoM over the feet): in the arm and arm_torso sets too, where they are not
# chosen motions but that controller's balance.
balance_joints: '.*_(hip|knee|ankle)_.*'
# An arm whose palm has no target holds its pose in every set (its joints, per side): free,
# the QP swung it to the joint limits as a counterweight for the CoM task (drill_lift: the idle
# left arm at shoulder pitch 2.7 rad, and the swing's reaction turned the stance 30 deg).
arm_joints:
  left: 'left_(shoulder_.*|elbow|wrist_.*)_joint'
  right: 'right_(shoulder_.*|elbow|wrist_.*)_joint'
regularization: 1.0e-4
# HumanoidMimicGen's escalating free-joint sets; the first that reaches every target wins.
joint_sets:
  - name: arm
    joints: ['.*_(shoulder_.*|elbow|wrist_.*)_joint']
    floating_base: false
  - name: arm_torso
    joints: ['.*_(shoulder_.*|elbow|wrist_.*)_joint', 'waist_.*']
    floating_base: false
  - name: arm_legs
    joints: ['.*_(shoulder_.*|elbow|wrist_.*)_joint', '.*_(hip|knee|ankle)_.*']
    floating_base: true
  - name: full_body
    joints: ['.*']
    floating_base: true
# Soft shaping tasks are tie-breakers: weights far below the palm tasks (1.0), or they win.
# Weighted joint displacement from the start (a leg joint costs ten times an arm joint).
# A tie-breaker between solutions: weights this small leave the palm error under 1 mm.
displacement:
  - {joints: '.*_(hip|knee|ankle)_.*', weight: 1.0e-4}
  - {joints: 'waist_.*', weight: 5.0e-5}
  - {joints: '.*', weight: 1.0e-5}
