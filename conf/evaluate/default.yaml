# Closed-loop policy evaluation in physics (pipeline/evaluate, docs/evaluate.md): episode i
# starts where generate_demos' trial i did, runs the task's horizon, the policy is queried at
# the dataset rate. Writes artifacts/<task>/evaluate/<policy>/.
# The policy train_policy trains (the DAG: dvc.yaml's evaluate depends on its pretrained_model/);
# evaluate.policy=replay plays generate_demos' trials back (the harness check).
policy: ${train_policy.policy}   # replay | act | diffusion | flow | groot
checkpoint: null        # null: artifacts/<task>/train_policy/<policy>/pretrained_model
episodes: 20
first_episode: 0
horizon_s: null         # null: the task's horizon_s
num_workers: 1
device: cpu
allow_other_task: false
# Chunk execution for checkpoint policies (docs/evaluate.md): receding | ensemble.
execution: {mode: receding, ensemble_coeff: 0.01, grasp_threshold: 0.5, stand_threshold: 0.03}
video: {count: 2, cameras: [third_person, ego], width: 320, height: 240}
