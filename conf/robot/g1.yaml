# Unitree G1 29-DoF, as shipped in the mjlab 1.6.0 wheel (derived from MuJoCo Menagerie).
# Actuator data follows mjlab's g1_constants.py: effort limits (Nm) and reflected rotor
# inertia (armature, kg m^2) per motor family; the ankles and waist pitch/roll are 4-bar
# linkages driven by two 5020 motors, hence twice the 5020 values.
name: g1
model:
  wheel: mjlab==1.6.0
  wheel_sha256: 03d003854e2f44c48330c6dcf4c2253ff7641bb569747846825a21b9efa8540b
  wheel_subdir: mjlab/asset_zoo/robots/unitree_g1/xmls
  dir: assets/g1
  mjcf: g1.xml
base_height: 0.793
# Joint groups are matched by regular expression, first match wins; every hinge must match.
actuators:
  - {joints: '.*_ankle_(pitch|roll)_joint', effort: 50.0, armature: 0.00721945}
  - {joints: 'waist_(pitch|roll)_joint', effort: 50.0, armature: 0.00721945}
  - {joints: '.*_hip_(pitch|yaw)_joint|waist_yaw_joint', effort: 88.0, armature: 0.01017752}
  - {joints: '.*_(hip_roll|knee)_joint', effort: 139.0, armature: 0.02510192}
  - {joints: '.*_wrist_(pitch|yaw)_joint', effort: 5.0, armature: 0.00425}
  - {joints: '.*_(shoulder_pitch|shoulder_roll|shoulder_yaw|elbow|wrist_roll)_joint', effort: 25.0, armature: 0.00360973}
# Home pose (rad); joints not listed are 0. Legs as HumanoidMimicGen's G1 init_qpos; arms as
# mjlab's home keyframe (forearms down beside the body: in this MJCF a zero elbow holds the
# forearm level, so HumanoidMimicGen's arm angles would carry the hands out front at 0.88 m,
# into tables and panels while walking).
home:
  left_hip_pitch_joint: -0.1
  right_hip_pitch_joint: -0.1
  left_knee_joint: 0.3
  right_knee_joint: 0.3
  left_ankle_pitch_joint: -0.2
  right_ankle_pitch_joint: -0.2
  left_shoulder_pitch_joint: 0.2
  right_shoulder_pitch_joint: 0.2
  left_shoulder_roll_joint: 0.2
  right_shoulder_roll_joint: -0.2
  left_elbow_joint: 1.28
  right_elbow_joint: 1.28
# Joint PD gains that hold the home pose in physics (measured: ankles 400/10 and
# hips/knees 300/10 stand with 0.05 deg tilt and 6 mm drift over 5 s).
stand_gains:
  - {joints: '.*_ankle_(pitch|roll)_joint', kp: 400.0, kd: 10.0}
  - {joints: '.*_(hip_pitch|hip_roll|hip_yaw|knee)_joint|waist_.*', kp: 300.0, kd: 10.0}
  - {joints: '.*_wrist_(pitch|yaw)_joint', kp: 20.0, kd: 0.5}
  - {joints: '.*_(shoulder_.*|elbow|wrist_roll)_joint', kp: 100.0, kd: 2.0}
feet:
  # Replace the seven 1 cm foot capsules by one box sole per foot (walks robustly).
  box_soles: true
  sole_size: [0.186, 0.07, 0.01]   # full extents, m
  sole_offset: [0.039, 0.0, -0.03] # from the ankle-roll link origin, m
  friction: [1.0, 0.005, 0.0001]
hands:
  # Rubber hands grasp through one MuJoCo adhesion actuator per palm (like a suction gripper).
  adhesion_bodies: {left: left_wrist_yaw_link, right: right_wrist_yaw_link}
  adhesion_gain: 150.0   # N at full grasp signal
  palm_sites: {left: left_palm, right: right_palm}
# Extra frames placo's HumanoidRobot expects, added as sites with MjSpec.
placo_sites:
  trunk: {body: torso_link, pos: [0.0, 0.0, 0.0]}
  left_hip_yaw: {body: left_hip_yaw_link, pos: [0.0, 0.0, 0.0]}
  right_hip_yaw: {body: right_hip_yaw_link, pos: [0.0, 0.0, 0.0]}
cameras:
  ego: {body: torso_link, pos: [0.08, 0.0, 0.47], xyaxes: [0, -1, 0, 0.643, 0, 0.766], fovy: 90.0}
  third_person: {pos: [-1.2, -2.2, 1.8], target_body: pelvis, fovy: 60.0}
render:
  decimate_target_reduction: 0.95   # share of triangles removed from visual meshes
