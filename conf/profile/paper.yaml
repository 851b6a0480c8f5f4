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
