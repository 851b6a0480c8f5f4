# The task's LeRobot v3 dataset in the layout Isaac-GR00T's fine-tuning reads (LeRobot v2.1
# files + meta/modality.json), for fine-tuning GR00T N1.6 on a GPU (docs/policy.md).
source_stage: generate_demos  # artifacts/<task>/<source_stage>/lerobot
vcodec: libx264                 # H.264 mp4s: every video backend GR00T's loader uses decodes them
