# HumanoidMimicGen data generation in physics (pipeline/generate). The default profile makes
# 100 accepted box_lift demos on a laptop CPU.
num_demos: 100
max_trials: 300
num_workers: 1
shard: 0
num_shards: 1
motion_noise: 0.01
init_noise: {joint: 0.02, base_xy: 0.03, base_yaw_deg: 3.0}
collision_check: true
locomotion_interleaving: true
track_orientation: true
settle_s: 0.5
walk_timeout_s: 30.0
keep_rejected: false
render:
  cameras: [ego]
  image_height: 128
  image_width: 128
  use_videos: true
