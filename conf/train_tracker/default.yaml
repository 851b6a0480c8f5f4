# Contact-aware whole-body tracker (pipeline/tracker; docs/tracker.md): reference HOI clips
# executed by a learned policy in MuJoCo physics. CPU setting: distillation of the recorded
# whole-body controller (+ DAgger rounds), then PPO (~40 min on this shared 2-core machine).
# Outputs: artifacts/<task>/train_tracker/ (checkpoint.pt, dvclive/, metrics.json, episodes/).
references:
  source_stage: generate_demos  # artifacts/<task>/generate_demos/episodes: the training clips
  max_clips: 0                  # 0: all
  holdout_every: 3              # episodes 2, 5, 8, ... are held out (evaluation only)
  # More evaluation sets, name -> folder of MCAP episodes relative to artifacts_root (skipped
  # while the folder is empty), e.g. the DiT's generated samples.
  extra_sets:
    dit: ${task.name}/train_dit/eval/${task.name}/samples
  hand_contact_m: 0.05          # as train_dit.data: palm within 5 cm of the object surface
  foot_contact_m: 0.02          # lowest sole point below 2 cm
  anchor_body: pelvis
  tracked_bodies: [pelvis, torso_link, left_hip_roll_link, right_hip_roll_link, left_knee_link, right_knee_link,
                   left_ankle_roll_link, right_ankle_roll_link, left_shoulder_roll_link, right_shoulder_roll_link,
                   left_elbow_link, right_elbow_link, left_wrist_yaw_link, right_wrist_yaw_link]
contact_guidance: true          # false: no contact terms in observation, reward or termination
num_envs: 16
policy_hz: 50                   # 10 physics steps (500 Hz) per action
episode_s: 10.0                 # training episodes: from a sampled clip time, at most this long
action_scale: 0.25              # joint target = reference + 0.25 * effort / kp * action (mjlab)
num_threads: 1
resume: true
obs:
  future_steps: [1, 2, 5, 10]   # reference frames ahead (20, 40, 100, 200 ms)
  bps_points: 64
  bps_radius: 0.6
  bps_seed: 0
  joint_vel_scale: 0.05
reward:                         # exp(-err / sigma^2); total = weighted mean of kernels - penalties
  anchor_pos: {weight: 0.5, sigma: 0.3}
  anchor_ori: {weight: 0.5, sigma: 0.4}
  body_pos: {weight: 1.0, sigma: 0.3}
  body_ori: {weight: 1.0, sigma: 0.4}
  joint_vel: {weight: 0.5, sigma: 3.0}
  object_pos: {weight: 1.0, sigma: 0.3}
  object_ori: {weight: 0.5, sigma: 0.4}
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
  actor_hidden: [512, 256, 128]
  critic_hidden: [512, 256, 128]
  init_std: 0.1
distill:
  epochs: 30
  batch_size: 512
  lr: 1.0e-3
  dagger_rounds: 12
  dagger_steps: 200
  dagger_epochs: 3
  dagger_noise: 0.1
ppo:
  iterations: 300
  steps_per_env: 24
  epochs: 5
  minibatches: 4
  lr: 1.0e-4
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
  clips: 0                      # per set (0: all)
  train_clips: 10               # the training set's first 10 (fit check; held-out is the result)
  max_s: 30.0                   # each clip from its start, at most this long
  write_episodes: 3             # tracked MCAP episodes per set
