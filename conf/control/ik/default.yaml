# Whole-body IK with placo on the simulated G1 MJCF (pipeline/control/ik).
iterations: 60
position_tolerance: 0.01
orientation_tolerance_deg: 8.0
orientation_weight: 0.3
trunk_weight: 1.0e-4
com_margin: 0.02
pelvis_level_weight: 1.0e-3
com_centre_weight: 1.0e-4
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
