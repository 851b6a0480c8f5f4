# Whole-body control of the G1: lower-body locomotion, whole-body IK, sphere collision model.
defaults:
  - locomotion: default
  - collision: default
  - ik: default
  - facade: default
  - _self_
