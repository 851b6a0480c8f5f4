# Visuomotor policy on the task's generated demos (docs/policy.md). Pick one with
# train_policy.policy=flow|groot|act|diffusion; outputs artifacts/<task>/train_policy/<policy>/.
policy: flow
# The dataset: artifacts/<task>/<source_stage>/lerobot (dvc.yaml tracks exactly this folder).
source_stage: generate_demos
camera: ego
val_episodes: 5      # the last 5 episodes: held-out loss, best_model/
num_threads: 0       # torch threads (0: torch's default)
# The same for every policy type: LeRobot's NormalizationMode per feature type, statistics
# from the dataset's meta/stats.json.
normalization: {VISUAL: MEAN_STD, STATE: MIN_MAX, ACTION: MIN_MAX}
train:
  steps: 2500         # ~0.9 s per flow step on one contended core of the 2-core dev box
  batch_size: 32
  log_every: 25
  checkpoint_every: 250
  val_batches: 4
  resume: true
# Fields of each policy's LeRobot config class; the rest keeps that class's defaults.
policies:
  flow:
    chunk_size: 16
    n_action_steps: 8
    image_size: 64
    vision_channels: [16, 32, 64]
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
    chunk_size: 16       # GR00T N1's action horizon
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
    pretrained_backbone_weights: null   # ResNet-18 from scratch (no ImageNet download offline)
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
    down_dims: [128, 256, 512]
    noise_scheduler_type: DDIM
    num_train_timesteps: 100
    num_inference_steps: 10
