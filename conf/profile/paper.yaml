# @package _global_
# Paper scale (GPU machine).
profile_name: paper
scene_check:
  episodes: 20
  duration_s: 10.0
render_dataset:
  cameras: [ego, third_person]
  image_height: 256
  image_width: 256
train_dit:
  window: {keys: 32, overlap: 4, waypoint_every: 4}
  model: {hidden: 512, layers: 8, heads: 8, mlp_ratio: 4.0, dropout: 0.1, bps_hidden: 512}
  diffusion: {steps: 1000}
  sampling: {ddim_steps: 50}
  train: {steps: 200000, batch_size: 256, lr: 0.0001, log_every: 500, checkpoint_every: 5000}
  eval: {write_samples: 10}
generate_demos:
  num_demos: 1000
  max_trials: 3000
  num_workers: 16
  render:
    cameras: [ego, third_person]
    image_height: 256
    image_width: 256
train_tracker:
  # The paper's setting is GPU-batched physics (MuJoCo Warp, 4096 envs, ~30k PPO iterations:
  # 0.3-3 G samples); this environment is CPU MuJoCo (pipeline/tracker/env.py), so this profile
  # scales what the CPU env runs: more envs and iterations, the mjlab PPO learning rate.
  num_envs: 64
  episode_s: 10.0
  distill: {epochs: 100}
  ppo: {iterations: 30000, lr: 1.0e-3, checkpoint_every: 100}
  eval: {write_episodes: 10}
