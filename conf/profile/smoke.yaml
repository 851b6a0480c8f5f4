# @package _global_
# CI scale: the whole pipeline in minutes.
profile_name: smoke
scene_check:
  episodes: 1
  duration_s: 1.0
render_dataset:
  image_height: 64
  image_width: 64
train_dit:
  text: {encoder: hashing, dim: 64}
  window: {keys: 8, overlap: 2, waypoint_every: 3}
  model: {hidden: 32, layers: 1, heads: 2, bps_hidden: 32}
  diffusion: {steps: 20}
  sampling: {ddim_steps: 5}
  train: {steps: 40, batch_size: 8, log_every: 10, checkpoint_every: 20}
  eval: {write_samples: 1}
generate_demos:
  num_demos: 2
  max_trials: 6
  render:
    image_height: 64
    image_width: 64
