task:
  name: box_lift
  description: Lift the box from the table with both hands.
  prompts:
  - Lift the box from the table.
  - Pick up the box on the table with both hands.
  horizon_s: 25.0
  robot:
    pos:
    - 0.0
    - 0.0
    yaw_deg: 0.0
  fixtures:
  - name: table
    placement:
      pos:
      - 2.0
      - 0.0
      - 0.0
      yaw_deg: 180.0
    randomize:
      x:
      - -0.02
      - 0.02
      'y':
      - -0.02
      - 0.02
      yaw_deg:
      - -3.6
      - 3.6
    friction:
    - 1.0
    - 0.005
    - 0.0001
    geoms:
    - name: top
      type: box
      size:
      - 0.3
      - 0.6
      - 0.02
      pos:
      - 0.0
      - 0.0
      - 0.7
      rgba:
      - 0.55
      - 0.45
      - 0.35
      - 1
    - name: leg_fl
      type: box
      size:
      - 0.025
      - 0.025
      - 0.34
      pos:
      - 0.26
      - 0.56
      - 0.34
      rgba:
      - 0.3
      - 0.3
      - 0.3
      - 1
    - name: leg_fr
      type: box
      size:
      - 0.025
      - 0.025
      - 0.34
      pos:
      - 0.26
      - -0.56
      - 0.34
      rgba:
      - 0.3
      - 0.3
      - 0.3
      - 1
    - name: leg_bl
      type: box
      size:
      - 0.025
      - 0.025
      - 0.34
      pos:
      - -0.26
      - 0.56
      - 0.34
      rgba:
      - 0.3
      - 0.3
      - 0.3
      - 1
    - name: leg_br
      type: box
      size:
      - 0.025
      - 0.025
      - 0.34
      pos:
      - -0.26
      - -0.56
      - 0.34
      rgba:
      - 0.3
      - 0.3
      - 0.3
      - 1
    sites:
    - name: top
      pos:
      - 0.0
      - 0.0
      - 0.72
  objects:
  - name: box
    placement:
      relative_to: table/top
      pos:
      - -0.25
      - 0.0
      - 0.1005
      yaw_deg: 90.0
    randomize:
      x:
      - -0.01
      - 0.01
      'y':
      - -0.02
      - 0.02
      yaw_deg:
      - -1.8
      - 1.8
    mass: 1.5
    friction:
    - 2.0
    - 0.005
    - 0.0001
    geoms:
    - name: body
      type: box
      size:
      - 0.15
      - 0.125
      - 0.1
      rgba:
      - 0.76
      - 0.6
      - 0.42
      - 1
    sites:
    - name: bottom
      pos:
      - 0.0
      - 0.0
      - -0.1
  skills:
  - name: lift_box
    end_effectors:
    - left_palm
    - right_palm
    object: box
  success:
    predicate:
      all:
      - not:
          contact:
            a: box
            b: table
      - height:
          body: box
          above: table/top
          min: 0.2
      - near_hand:
          body: box
          max_dist: 0.4
robot:
  name: g1
  model:
    wheel: mjlab==1.6.0
    wheel_sha256: 03d003854e2f44c48330c6dcf4c2253ff7641bb569747846825a21b9efa8540b
    wheel_subdir: mjlab/asset_zoo/robots/unitree_g1/xmls
    dir: assets/g1
    mjcf: g1.xml
  base_height: 0.793
  actuators:
  - joints: .*_ankle_(pitch|roll)_joint
    effort: 50.0
    armature: 0.00721945
  - joints: waist_(pitch|roll)_joint
    effort: 50.0
    armature: 0.00721945
  - joints: .*_hip_(pitch|yaw)_joint|waist_yaw_joint
    effort: 88.0
    armature: 0.01017752
  - joints: .*_(hip_roll|knee)_joint
    effort: 139.0
    armature: 0.02510192
  - joints: .*_wrist_(pitch|yaw)_joint
    effort: 5.0
    armature: 0.00425
  - joints: .*_(shoulder_pitch|shoulder_roll|shoulder_yaw|elbow|wrist_roll)_joint
    effort: 25.0
    armature: 0.00360973
  home:
    left_hip_pitch_joint: -0.1
    right_hip_pitch_joint: -0.1
    left_knee_joint: 0.3
    right_knee_joint: 0.3
    left_ankle_pitch_joint: -0.2
    right_ankle_pitch_joint: -0.2
    left_shoulder_pitch_joint: 0.1
    right_shoulder_pitch_joint: 0.1
    left_elbow_joint: -0.1
    right_elbow_joint: -0.1
  stand_gains:
  - joints: .*_ankle_(pitch|roll)_joint
    kp: 400.0
    kd: 10.0
  - joints: .*_(hip_pitch|hip_roll|hip_yaw|knee)_joint|waist_.*
    kp: 300.0
    kd: 10.0
  - joints: .*_wrist_(pitch|yaw)_joint
    kp: 20.0
    kd: 0.5
  - joints: .*_(shoulder_.*|elbow|wrist_roll)_joint
    kp: 100.0
    kd: 2.0
  feet:
    box_soles: true
    sole_size:
    - 0.186
    - 0.07
    - 0.01
    sole_offset:
    - 0.039
    - 0.0
    - -0.03
    friction:
    - 1.0
    - 0.005
    - 0.0001
  hands:
    adhesion_bodies:
      left: left_wrist_yaw_link
      right: right_wrist_yaw_link
    adhesion_gain: 150.0
    palm_sites:
      left: left_palm
      right: right_palm
  placo_sites:
    trunk:
      body: torso_link
      pos:
      - 0.0
      - 0.0
      - 0.0
    left_hip_yaw:
      body: left_hip_yaw_link
      pos:
      - 0.0
      - 0.0
      - 0.0
    right_hip_yaw:
      body: right_hip_yaw_link
      pos:
      - 0.0
      - 0.0
      - 0.0
  cameras:
    ego:
      body: torso_link
      pos:
      - 0.08
      - 0.0
      - 0.47
      xyaxes:
      - 0
      - -1
      - 0
      - 0.643
      - 0
      - 0.766
      fovy: 90.0
    third_person:
      pos:
      - -1.2
      - -2.2
      - 1.8
      target_body: pelvis
      fovy: 60.0
  render:
    decimate_target_reduction: 0.95
sim:
  physics_hz: 500
  control_hz: 250
  state_hz: 50
  dataset_hz: 25
  integrator: implicitfast
  floor_friction:
  - 1.0
  - 0.005
  - 0.0001
control:
  locomotion: {}
  collision: {}
  ik:
    iterations: 60
    position_tolerance: 0.01
    orientation_tolerance_deg: 8.0
    orientation_weight: 0.3
    trunk_weight: 0.05
    com_margin: 0.02
    regularization: 0.0001
    joint_sets:
    - name: arm
      joints:
      - .*_(shoulder_.*|elbow|wrist_.*)_joint
      floating_base: false
    - name: arm_torso
      joints:
      - .*_(shoulder_.*|elbow|wrist_.*)_joint
      - waist_.*
      floating_base: false
    - name: arm_legs
      joints:
      - .*_(shoulder_.*|elbow|wrist_.*)_joint
      - .*_(hip|knee|ankle)_.*
      floating_base: true
    - name: full_body
      joints:
      - .*
      floating_base: true
    displacement:
    - joints: .*_(hip|knee|ankle)_.*
      weight: 0.01
    - joints: waist_.*
      weight: 0.005
    - joints: .*
      weight: 0.001
scene_check:
  episodes: 3
  duration_s: 3.0
  min_pelvis_height: 0.6
  max_tilt_deg: 15.0
render_dataset:
  cameras:
  - ego
  image_height: 128
  image_width: 128
  use_videos: true
profile_name: default
seed: 0
artifacts_root: artifacts
