# @package _global_
# CI scale: the whole pipeline in minutes.
profile_name: smoke
scene_check:
  episodes: 1
  duration_s: 1.0
render_dataset:
  image_height: 64
  image_width: 64
