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
train_policy:
  val_episodes: 0
  train: {steps: 12, batch_size: 4, log_every: 2, checkpoint_every: 4, val_batches: 0}
  policies:
    flow: {image_size: 32, vision_channels: [16, 32], dim_model: 32, n_heads: 2, n_encoder_layers: 1,
           n_decoder_layers: 1, dim_feedforward: 64, text_encoder: hashing, text_dim: 64}
    groot: {image_size: 32, patch_size: 8, dim_model: 32, n_heads: 2, n_vision_layers: 1, n_backbone_layers: 1,
            n_dit_layers: 1, text_encoder: hashing, text_dim: 64}
    act: {dim_model: 32, dim_feedforward: 64, n_encoder_layers: 1, n_vae_encoder_layers: 1, n_heads: 2,
          latent_dim: 8, vision_backbone: resnet18}
    diffusion: {down_dims: [16, 32], diffusion_step_embed_dim: 16, spatial_softmax_num_keypoints: 8,
                num_train_timesteps: 10, num_inference_steps: 2, n_groups: 4}
generate_demos:
  num_demos: 2
  max_trials: 6
  render:
    image_height: 64
    image_width: 64
evaluate:
  episodes: 2
  video: {count: 1, width: 160, height: 120}
train_tracker:
  references: {max_clips: 3}
  num_envs: 4
  episode_s: 1.0
  model: {actor_hidden: [64, 64], critic_hidden: [64, 64]}
  distill: {epochs: 2, batch_size: 256, dagger_rounds: 1, dagger_steps: 4, dagger_epochs: 1}
  ppo: {iterations: 2, steps_per_env: 8, epochs: 1, minibatches: 2, critic_warmup: 1, checkpoint_every: 1}
  eval: {clips: 1, train_clips: 1, max_s: 1.0, write_episodes: 1}
