# Closed-loop policy evaluation in physics (pipeline/evaluate, docs/evaluate.md): episode i
# starts where generate_demos' trial i did, runs the task's horizon, the policy is queried at
# the dataset rate. Writes artifacts/<task>/evaluate/<policy>/.
policy: replay          # replay | act | diffusion | flow | groot
checkpoint: null        # null: artifacts/<task>/train_policy/<policy>/pretrained_model
episodes: 20
first_episode: 0
horizon_s: null         # null: the task's horizon_s
num_workers: 1
device: cpu
allow_other_task: false
video: {count: 2, cameras: [third_person, ego], width: 320, height: 240}
