# Replay recorded episodes (no physics) and write a LeRobot v3 dataset at sim.dataset_hz.
cameras: [ego]
image_height: 128
image_width: 128
use_videos: true
