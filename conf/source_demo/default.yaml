# The task's one source demonstration (artifacts/<task>/source/episode.mcap):
#   scripted: the task's demo: script, executed in physics by the controller facade
#   npz:      a retargeted whole-body motion (mjlab motion-tracking npz), kinematic
#   lerobot:  an episode of a LeRobot v3 dataset written by hoiforge, kinematic
kind: scripted
path: null
episode_index: 0
object: null
seed: null
