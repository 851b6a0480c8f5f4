# The report (pipeline/report): tables and PNG figures from the metrics files under
# artifacts_root, as artifacts/report/report.md and a self-contained report.html.
tasks: []          # []: every task that has artifacts
strip_frames: 5
# Published average PSRs (HumanoidMimicGen, 9 tasks, 1000 demos per task) beside this
# project's measurement: `policy` names the evaluate/<policy> folder that measures the row on
# the current configuration; a row without one needs its experiment (`command`).
published:
  - {paper: HumanoidMimicGen, row: "generated demos (full)", psr: 0.89, policy: groot,
     command: "dvc exp run -S evaluate.policy=groot -S train_policy.policy=groot"}
  - {paper: HumanoidMimicGen, row: "flow matching policy", psr: 0.86, policy: flow,
     command: "dvc exp run -S evaluate.policy=flow -S train_policy.policy=flow"}
  - {paper: HumanoidMimicGen, row: "Diffusion Policy", psr: 0.51, policy: diffusion,
     command: "dvc exp run -S evaluate.policy=diffusion -S train_policy.policy=diffusion"}
  - {paper: HumanoidMimicGen, row: "1 source demo only", psr: 0.26, policy: null,
     command: "needs train_policy on the source demo itself (a train_policy dataset switch)"}
  - {paper: HumanoidMimicGen, row: "no motion noise", psr: 0.49, policy: null,
     command: "dvc exp run -S generate_demos.motion_noise=0"}
  - {paper: HumanoidMimicGen, row: "no initial-state noise", psr: 0.51, policy: null,
     command: "dvc exp run -S generate_demos.init_noise.joint=0 -S generate_demos.init_noise.base_xy=0 -S generate_demos.init_noise.base_yaw_deg=0"}
  - {paper: HumanoidMimicGen, row: "DexMimicGen-like generation", psr: 0.33, policy: null,
     command: "dvc exp run -S generate_demos.locomotion_interleaving=false -S generate_demos.collision_check=false"}
