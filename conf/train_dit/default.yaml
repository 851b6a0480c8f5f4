# SimGenHOI key-action DiT (pipeline/hoi; docs/hoi.md): trained on the selected task's episodes
# plus any extra sources, evaluated per task on held-out episodes.
# Outputs: artifacts/<group>/train_dit/ (group: the task's name; e.g. multitask for several).
group: ${task.name}
# The selected task's episodes, artifacts/${task.name}/<source_stage>/episodes (paths via
# pipeline/artifacts/paths.py); dvc.yaml tracks exactly this directory.
source_stage: generate_demos
# One model across tasks: more {task, stage} sources, e.g. [{task: push_button, stage:
# generate_demos}]. Not DVC dependencies (DVC cannot template a list into deps): the list is a
# param (changing it re-runs), metrics.json records their episode counts and data digest.
extra_sources: []
data:
  hand_contact_m: 0.05   # palm within 5 cm of the object surface
  foot_contact_m: 0.02   # lowest sole point below 2 cm
  holdout_every: 3       # episodes 2, 5, 8, ... of each task are held out
  normalize: per_task    # feature standardization per task (shared: one set for all tasks)
keyactions:
  enabled: true          # false: every frame is a key (the dense ablation)
  threshold: 0.2         # weighted error (m-equivalent) every segment must stay under
  max_gap_s: 1.0
  contact_mode: hold
  weights: {hands: 2.0, feet: 2.0, root: 1.0, object: 1.0, joints: 0.5, rotations: 0.3, contacts: 0.5}
window:
  keys: 96               # a generated demo (~50-90 keys) fits one window
  overlap: 16
  waypoint_every: 4
  train_stride: 2        # training windows also start every n keys (0: generation's plan only)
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
  # noise | retrieval: each window starts from noise, or from the training motion nearest to
  # the query by its conditioning (initial state, waypoints, target; pipeline/hoi/retrieval.py)
  # diffused to init_strength of the trajectory, then the sampler's remaining steps (SDEdit).
  # retrieval is the default: four tasks, 9000 steps, held-out MPJPE 14.8 / 15.3 / 52.4 / 37.2 mm
  # (box_lift / push_button / drill_lift / pick_drill_from_holder) against noise 21.9 / 24.5 /
  # 64.0 / 53.7 and nearest-neighbour retrieval 18.4 / 30.1 / 57.3 / 42.4 (docs/hoi.md).
  init: retrieval
  # (0, 1], the fraction of the diffusion trajectory re-run. Measured on the box_lift validation
  # split (54 train / 13 validation of the training demos, benchmarks/dit_validation.py, a
  # 1000-step checkpoint of this profile; docs/hoi.md): with init_timing retrieval and
  # init_hold [root_pos], 0.05 (one denoising call at step 0 on the aligned start) 21.1 mm
  # against 21.7 at 0.1 and 22.5 at 0.3; without the hold 29.5 / 31.9 / 32.9 mm.
  init_strength: 0.05
  # model | retrieval | matched: who sets the key times (tau). The denoiser's are its weakest
  # channel; matched keeps the retrieved times only when the key counts match (rare: box_lift
  # demos have 100-246 keys). Validation split: retrieval is better at every strength and
  # length measured (1000 steps, 0.3: 37.3 -> 32.9 mm, foot sliding 2.26 -> 1.65; 0.1: 36.9 ->
  # 31.9; 500 steps, 0.3: 53.1 -> 44.0).
  init_timing: retrieval
  # Retrieval distance: + this x |key-count difference| / query key count (the query's length;
  # 0: the nearest-neighbour baseline's distance). 0.2: pick_drill_from_holder 42.2 -> 37.2 mm.
  retrieval_key_count_weight: 0.2
  # The retrieved keys adapted to the query's object conditions before sampling (object onto
  # its start, waypoints and target; the body's approach follows: pipeline/hoi/alignment.py).
  # Validation split, the retrieved keys alone: MPJPE 24.3 -> 19.7 mm, object 1.70 -> 0.17
  # cm, foot sliding 1.21 -> 1.26 (dense nearest neighbour: 32.5 mm, 1.31 cm, 0.89); the DiT
  # from it (500 steps, 0.3, matched): 54.3 -> 53.1 mm.
  retrieval_align: true
  # Feature groups held at the (aligned) retrieved motion's in every x0 estimate: the denoiser
  # moves the pelvis most (one call at step 0: root error 1.8 -> 2.8 cm). Validation split,
  # 1000 steps, 0.05, timing retrieval: [] 29.5 mm / 0.86 cm object / foot sliding 1.54;
  # [root_pos] 21.1 / 0.85 / 1.30; [root_pos, obj_pos, obj_rot] 21.2 / 0.33 / 1.30 (the DiT
  # then generates joints and contacts; nearest neighbour 32.5 / 1.31 / 0.89; the aligned
  # start alone 19.7 / 0.17 / 1.26: the DiT does not add to it at 1000 steps).
  init_hold: [root_pos, obj_pos, obj_rot]
# What generated keys go through before interpolation (pipeline/hoi/postprocess.py): the
# object keeps its initial pose (a condition) until a hand's predicted contact first exceeds
# contact_threshold; per foot, runs of keys whose predicted contact exceeds it get one ankle
# pose (the initial state's for a stance it starts, else the run's mean) by leg IK; key points
# then come from forward kinematics of the joints (what is measured is what is written).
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
  ema_decay: 0.999       # samples use the weights' moving average (0: off)
  # constant | cosine (warm-up, then a cosine decay to lr * min_lr_ratio); cosine measured worse
  # at the default budget (two tasks, 3000 steps: box_lift 20.7 vs 19.8 mm, push_button 27.6 vs 24.0)
  lr_schedule: constant
  warmup_steps: 200
  min_lr_ratio: 0.05
  # Training's diffusion steps from the first this fraction only (the levels sampling from a
  # retrieved start visits). Validation split, 1000 steps: 0.3 is worse at every sampling
  # setting (0.1, timing retrieval: 35.1 mm against 31.9 with 1.0), though its loss is lower.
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
