# SimGenHOI key-action DiT (pipeline/hoi; docs/hoi.md). One model across the tasks whose
# episodes `sources` lists, evaluated per task. Outputs: artifacts/<group>/train_dit/.
group: multitask
# Episode sources resolved through pipeline/artifacts/paths.py: artifacts/<task>/<stage>/episodes.
# Today only scene_check writes episodes (the robot standing still); generate_demos and
# mutual_finetune plug in here as more {task, stage} entries.
sources:
  - {task: box_lift, stage: scene_check}
  - {task: push_button, stage: scene_check}
data:
  hand_contact_m: 0.05   # palm within 5 cm of the object surface
  foot_contact_m: 0.02   # lowest sole point below 2 cm
  holdout_every: 3       # episodes 2, 5, 8, ... of each task are held out
keyactions:
  enabled: true          # false: every frame is a key (the dense ablation)
  threshold: 0.02        # weighted error (m-equivalent) every segment must stay under
  max_gap_s: 0.5
  contact_mode: hold
  weights: {hands: 2.0, feet: 2.0, root: 1.0, object: 1.0, joints: 0.5, rotations: 0.3, contacts: 0.5}
window:
  keys: 16
  overlap: 2
  waypoint_every: 4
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
  output_hz: ${sim.control_hz}
train:
  steps: 3000
  batch_size: 32
  lr: 0.0005
  weight_decay: 0.0
  grad_clip: 1.0
  log_every: 50
  checkpoint_every: 500
  resume: true
eval:
  ankle_height_m: 0.08
  toe_height_m: 0.04
  penetration_m: 0.005
  sample_seed: 0
  write_samples: 2
