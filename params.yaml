task:
  name: box_lift
  description: Lift the box from the table with both hands.
  prompts:
  - Lift up the box.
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
      - 0.35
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
      - 0.31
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
      - 0.31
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
      - -0.31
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
      - -0.31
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
    - 0.03
    - 0.0001
    condim: 4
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
  examples:
  - name: lifted_in_front_of_robot
    success: true
    robot:
      pos:
      - 1.2
      - 0.0
      joints:
        left_shoulder_pitch_joint: 0.1
        right_shoulder_pitch_joint: 0.1
        left_shoulder_roll_joint: 0.0
        right_shoulder_roll_joint: 0.0
        left_elbow_joint: -0.1
        right_elbow_joint: -0.1
    objects:
      box:
        pos:
        - 1.7
        - 0.0
        - 1.0
        yaw_deg: 90.0
  - name: resting_on_table
    success: false
    objects:
      box:
        pos:
        - 1.75
        - 0.0
        - 0.8195
        yaw_deg: 90.0
  - name: lifted_no_hand_near
    success: false
    objects:
      box:
        pos:
        - 1.75
        - 0.0
        - 1.0
        yaw_deg: 90.0
  - name: lifted_too_little
    success: false
    robot:
      pos:
      - 1.2
      - 0.0
    objects:
      box:
        pos:
        - 1.7
        - 0.0
        - 0.9
        yaw_deg: 90.0
  demo:
    steps:
    - label: approach
      walk_to:
        object: box
        pos:
        - 0.0
        - 0.42
        yaw_deg: -90.0
    - label: raise
      reach:
        object: box
        palms:
          left_palm:
          - 0.3
          - 0.22
          - 0.1
          right_palm:
          - -0.3
          - 0.22
          - 0.1
    - label: pre_contact
      reach:
        object: box
        palms:
          left_palm:
          - 0.26
          - 0.0
          - 0.1
          right_palm:
          - -0.26
          - 0.0
          - 0.1
    - label: lower
      reach:
        object: box
        palms:
          left_palm:
          - 0.26
          - 0.0
          - 0.0
          right_palm:
          - -0.26
          - 0.0
          - 0.0
        orient:
          left_palm:
          - 0.0
          - 0.0
          - -90.0
          right_palm:
          - 0.0
          - 0.0
          - -90.0
        tolerance: 0.04
    - label: contact
      reach:
        object: box
        palms:
          left_palm:
          - 0.17
          - 0.0
          - 0.0
          right_palm:
          - -0.17
          - 0.0
          - 0.0
        orient:
          left_palm:
          - 0.0
          - 0.0
          - -90.0
          right_palm:
          - 0.0
          - 0.0
          - -90.0
        tolerance: 0.04
    - label: grasp
      grasp:
        left: 1.0
        right: 1.0
    - label: lift
      move:
        palms:
          left_palm:
          - 0.0
          - 0.0
          - 0.25
          right_palm:
          - 0.0
          - 0.0
          - 0.25
    - label: hold
      hold: 1.0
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
    left_shoulder_pitch_joint: 0.2
    right_shoulder_pitch_joint: 0.2
    left_shoulder_roll_joint: 0.2
    right_shoulder_roll_joint: -0.2
    left_elbow_joint: 1.28
    right_elbow_joint: 1.28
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
  render_samples: 0
control:
  locomotion:
    solve_hz: 125
    gait:
      single_support_s: 0.32
      double_support_ratio: 0.2
      startend_double_support_ratio: 1.0
      single_support_timesteps: 8
      com_height: 0.66
      foot_height: 0.06
      foot_rise_ratio: 0.2
      feet_spacing: 0.24
      zmp_margin: 0.02
      planned_steps: 8
      stop_steps: 2
      replan_period_s: 0.1
      max_step_forward: 0.26
      max_step_backward: 0.12
      max_step_lateral: 0.1
      max_step_yaw: 0.35
      command_deadband:
      - 0.01
      - 0.01
      - 0.02
      max_accel:
      - 0.5
      - 0.3
      - 1.0
      step_tolerance: 0.01
      com_supports: 4
      com_end_weight: 1000.0
      com_join_tolerance: 0.01
      com_feedforward_max_speed: 0.3
      stance_feet_measured: true
      stance_feet_measured_from:
      - 0.01
      - 2.0
    solver:
      feet:
        kp: 300.0
        weight: 10.0
      contact:
        model: hybrid
        length: 0.17
        width: 0.07
        mu: 0.8
        weight_moments: 0.001
        weight_forces: 1.0e-05
      com:
        kp: 100.0
        weight: 1.0
      pelvis_orientation:
        kp: 300.0
        weight: 1.0
      pelvis_height:
        kp: 100.0
        weight: 1.0
      upper_body:
        kp: 200.0
        weight: 1.0
      posture:
        kp: 100.0
        weight: 0.001
      com_feedforward: 1.0
      torque_limits: true
      joint_limits: false
    stand:
      pelvis_height_range:
      - 0.4
      - 0.78
      pelvis_height_rate: 0.15
      walk_pelvis_height_min: 0.66
      pelvis_height_ki: 3.0
      pelvis_height_bias_max: 0.05
      hip_hinge:
        height: 0.7
        pitch_per_m: 2.0
        max_pitch: 0.6
      upper_body_rate: 1.5
    push_recovery:
      enabled: true
      gain: 1.0
      deadband: 0.04
      step_deadband: 0.02
      max_offset:
      - 0.12
      - 0.2
      min_feet_width: 0.16
      max_feet_width: 0.45
      min_time_left: 0.05
      return_gain: 0.5
      return_step:
      - 0.04
      - 0.04
    fall:
      min_pelvis_height: 0.3
      foot_bodies:
      - left_ankle_roll_link
      - right_ankle_roll_link
      check_every: 5
  collision:
    margin: 0.01
    sample_spacing: 0.006
    coverage_tol: 0.0045
    grid_resolution: 0.01
    cache_dir: assets/cache/spheres
    floor_contact_bodies:
    - .*_ankle_roll_link
    self_collision: true
    self_exclude: []
    path_step: 0.05
  ik:
    iterations: 60
    tracking_converged_step: 0.0001
    position_tolerance: 0.01
    orientation_tolerance_deg: 8.0
    orientation_weight: 0.3
    trunk_weight: 0.0001
    com_margin: 0.02
    pelvis_height_range:
    - 0.4
    - 0.78
    hip_hinge:
      height: 0.7
      pitch_per_m: 2.0
      max_pitch: 0.6
    self_collision:
      depth: 0.005
      arm_links: .*_(shoulder_yaw|elbow|wrist_pitch|wrist_yaw)_link
      body_links: (pelvis|torso_link|.*_(hip_roll|hip_yaw|knee)_link)
      margin: 0.01
      trigger: 0.05
    balance_joints: .*_(hip|knee|ankle)_.*
    arm_joints:
      left: left_(shoulder_.*|elbow|wrist_.*)_joint
      right: right_(shoulder_.*|elbow|wrist_.*)_joint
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
      weight: 0.0001
    - joints: waist_.*
      weight: 5.0e-05
    - joints: .*
      weight: 1.0e-05
  facade:
    walk_to:
      gain_xy: 1.0
      gain_yaw: 1.5
      max_speed:
      - 0.3
      - 0.15
      - 0.5
      min_speed: 0.05
      position_tolerance: 0.05
      yaw_tolerance_deg: 5.0
      settle_s: 0.5
      pelvis_height: 0.75
    reach:
      joint_speed: 0.8
      height_speed: 0.12
      min_duration_s: 0.5
      settle_s: 0.6
      tolerance: 0.02
      refine_rounds: 3
      refine_settle_s: 0.4
    follow:
      iterations: 8
      max_ik_error: 0.05
      collision_depth: 0.01
      resolve_tolerance: 0.0001
    contact_bodies:
    - left_wrist_yaw_link
    - right_wrist_yaw_link
    - left_wrist_pitch_link
    - right_wrist_pitch_link
    - left_wrist_roll_link
    - right_wrist_roll_link
    carry_contact_bodies:
    - left_elbow_link
    - right_elbow_link
    - left_shoulder_yaw_link
    - right_shoulder_yaw_link
    - left_shoulder_roll_link
    - right_shoulder_roll_link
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
source_demo:
  kind: scripted
  path: null
  episode_index: 0
  object: null
  seed: null
annotate_skills:
  contact_dist: 0.0005
  contact_dist_kinematic: 0.03
  rest_speed: 0.02
  min_rest: 3
  walk_speed: 0.08
  min_gap: 3
  object_speed: 0.02
  overrides: {}
generate_demos:
  num_demos: 100
  max_trials: 300
  num_workers: 1
  shard: 0
  num_shards: 1
  motion_noise: 0.01
  init_noise:
    joint: 0.02
    base_xy: 0.03
    base_yaw_deg: 3.0
  collision_check: true
  locomotion_interleaving: true
  track_orientation: true
  palm_feedback:
    gain: 0.0
    max_offset: 0.03
  level_release:
    gain: 0.2
    tolerance_deg: 1.5
    max_angle_deg: 20.0
    check_s: 0.2
    max_s: 1.6
  settle_s: 0.5
  walk_timeout_s: 30.0
  stance_tolerance:
    position: 0.03
    yaw_deg: 3.0
  keep_rejected: false
  render:
    cameras:
    - ego
    image_height: 128
    image_width: 128
    use_videos: true
export_groot:
  source_stage: generate_demos
  vcodec: libx264
train_dit:
  group: box_lift
  source_stage: generate_demos
  extra_sources: []
  data:
    hand_contact_m: 0.05
    foot_contact_m: 0.02
    holdout_every: 3
    normalize: per_task
  keyactions:
    enabled: true
    threshold: 0.2
    max_gap_s: 1.0
    contact_mode: hold
    weights:
      hands: 2.0
      feet: 2.0
      root: 1.0
      object: 1.0
      joints: 0.5
      rotations: 0.3
      contacts: 0.5
  window:
    keys: 96
    overlap: 16
    waypoint_every: 4
    train_stride: 2
  text:
    encoder: minilm
    dim: 384
  bps:
    points: 1024
    radius: 0.6
    seed: 0
  model:
    hidden: 128
    layers: 4
    heads: 4
    mlp_ratio: 2.0
    dropout: 0.0
    bps_hidden: 128
  diffusion:
    steps: 100
    schedule: cosine
  sampling:
    sampler: ddim
    ddim_steps: 20
    output_hz: 250
    init: retrieval
    init_strength: 0.05
    init_timing: retrieval
    retrieval_key_count_weight: 0.2
    retrieval_align: true
    init_hold:
    - root_pos
    - obj_pos
    - obj_rot
  postprocess:
    object_rest: true
    foot_lock: true
    contact_threshold: 0.5
    ik_iterations: 10
    ik_damping: 0.001
  train:
    steps: 3000
    batch_size: 32
    lr: 0.0005
    weight_decay: 0.0
    grad_clip: 1.0
    ema_decay: 0.999
    lr_schedule: constant
    warmup_steps: 200
    min_lr_ratio: 0.05
    noise_max_fraction: 1.0
    log_every: 50
    checkpoint_every: 500
    resume: true
  eval:
    ankle_height_m: 0.08
    toe_height_m: 0.04
    penetration_m: 0.005
    sample_seed: 0
    write_samples: 2
train_policy:
  policy: flow
  source_stage: generate_demos
  camera: ego
  val_episodes: 5
  num_threads: 0
  normalization:
    VISUAL: MEAN_STD
    STATE: MIN_MAX
    ACTION: MIN_MAX
  train:
    steps: 2500
    batch_size: 32
    log_every: 25
    checkpoint_every: 250
    val_batches: 4
    resume: true
  policies:
    flow:
      chunk_size: 16
      n_action_steps: 8
      image_size: 64
      vision_channels:
      - 16
      - 32
      - 64
      dim_model: 128
      n_heads: 4
      n_encoder_layers: 1
      n_decoder_layers: 3
      dim_feedforward: 512
      text_encoder: minilm
      text_dim: 384
      num_inference_steps: 4
      optimizer_lr: 0.0003
    groot:
      chunk_size: 16
      n_action_steps: 8
      image_size: 64
      patch_size: 8
      dim_model: 128
      n_heads: 4
      n_vision_layers: 1
      n_backbone_layers: 1
      n_dit_layers: 3
      text_encoder: minilm
      text_dim: 384
      num_inference_steps: 4
      optimizer_lr: 0.0003
    act:
      chunk_size: 16
      n_action_steps: 8
      pretrained_backbone_weights: null
      dim_model: 256
      dim_feedforward: 1024
      n_encoder_layers: 2
      n_decoder_layers: 1
      n_vae_encoder_layers: 2
      optimizer_lr: 0.0001
      optimizer_lr_backbone: 0.0001
    diffusion:
      n_obs_steps: 2
      horizon: 16
      n_action_steps: 8
      pretrained_backbone_weights: null
      down_dims:
      - 128
      - 256
      - 512
      noise_scheduler_type: DDIM
      num_train_timesteps: 100
      num_inference_steps: 10
train_tracker:
  references:
    source_stage: generate_demos
    max_clips: 0
    holdout_every: 3
    extra_sets:
      dit: box_lift/train_dit/eval/box_lift/samples
    hand_contact_m: 0.05
    foot_contact_m: 0.02
    anchor_body: pelvis
    tracked_bodies:
    - pelvis
    - torso_link
    - left_hip_roll_link
    - right_hip_roll_link
    - left_knee_link
    - right_knee_link
    - left_ankle_roll_link
    - right_ankle_roll_link
    - left_shoulder_roll_link
    - right_shoulder_roll_link
    - left_elbow_link
    - right_elbow_link
    - left_wrist_yaw_link
    - right_wrist_yaw_link
  contact_guidance: true
  num_envs: 16
  policy_hz: 50
  episode_s: 10.0
  action_scale: 0.25
  num_threads: 1
  resume: true
  obs:
    future_steps:
    - 1
    - 2
    - 5
    - 10
    bps_points: 64
    bps_radius: 0.6
    bps_seed: 0
    joint_vel_scale: 0.05
  reward:
    anchor_pos:
      weight: 0.5
      sigma: 0.3
    anchor_ori:
      weight: 0.5
      sigma: 0.4
    body_pos:
      weight: 1.0
      sigma: 0.3
    body_ori:
      weight: 1.0
      sigma: 0.4
    joint_vel:
      weight: 0.5
      sigma: 3.0
    object_pos:
      weight: 1.0
      sigma: 0.3
    object_ori:
      weight: 0.5
      sigma: 0.4
    contact: 0.5
    action_rate: 0.002
    joint_limit: 1.0
  termination:
    enabled: true
    object_pos_m: 0.25
    hand_contact_frames: 10
    anchor_height_m: 0.25
    anchor_ori: 0.8
    end_effector_height_m: 0.25
  sampler:
    bin_s: 1.0
    uniform: 0.3
    decay: 0.9
  model:
    actor_hidden:
    - 512
    - 256
    - 128
    critic_hidden:
    - 512
    - 256
    - 128
    init_std: 0.1
  distill:
    epochs: 30
    batch_size: 512
    lr: 0.001
    dagger_rounds: 12
    dagger_steps: 200
    dagger_epochs: 3
    dagger_noise: 0.1
  ppo:
    iterations: 300
    steps_per_env: 24
    epochs: 5
    minibatches: 4
    lr: 0.0001
    desired_kl: 0.01
    gamma: 0.99
    lam: 0.95
    clip: 0.2
    value_coef: 1.0
    entropy_coef: 0.0
    max_grad_norm: 1.0
    critic_warmup: 10
    bc_coef: 1.0
    checkpoint_every: 10
  eval:
    clips: 0
    train_clips: 10
    max_s: 30.0
    write_episodes: 3
evaluate:
  policy: flow
  checkpoint: null
  episodes: 20
  first_episode: 0
  horizon_s: null
  num_workers: 1
  device: cpu
  allow_other_task: false
  execution:
    mode: receding
    ensemble_coeff: 0.01
    grasp_threshold: 0.5
    stand_threshold: 0.03
  video:
    count: 2
    cameras:
    - third_person
    - ego
    width: 320
    height: 240
report:
  tasks: []
  strip_frames: 5
  published:
  - paper: HumanoidMimicGen
    row: generated demos (full)
    psr: 0.89
    policy: groot
    command: dvc exp run -S evaluate.policy=groot -S train_policy.policy=groot
  - paper: HumanoidMimicGen
    row: flow matching policy
    psr: 0.86
    policy: flow
    command: dvc exp run -S evaluate.policy=flow -S train_policy.policy=flow
  - paper: HumanoidMimicGen
    row: Diffusion Policy
    psr: 0.51
    policy: diffusion
    command: dvc exp run -S evaluate.policy=diffusion -S train_policy.policy=diffusion
  - paper: HumanoidMimicGen
    row: 1 source demo only
    psr: 0.26
    policy: null
    command: needs train_policy on the source demo itself (a train_policy dataset
      switch)
  - paper: HumanoidMimicGen
    row: no motion noise
    psr: 0.49
    policy: null
    command: dvc exp run -S generate_demos.motion_noise=0
  - paper: HumanoidMimicGen
    row: no initial-state noise
    psr: 0.51
    policy: null
    command: dvc exp run -S generate_demos.init_noise.joint=0 -S generate_demos.init_noise.base_xy=0
      -S generate_demos.init_noise.base_yaw_deg=0
  - paper: HumanoidMimicGen
    row: DexMimicGen-like generation
    psr: 0.33
    policy: null
    command: dvc exp run -S generate_demos.locomotion_interleaving=false -S generate_demos.collision_check=false
profile_name: default
seed: 0
artifacts_root: artifacts
task_digest: 5082c35337dc
