# Replay recorded episodes (no physics) and write a LeRobot v3 dataset at sim.dataset_hz; the
# render settings are conf/render's.
defaults:
  - /render@_here_: default
  - _self_
