# hoiforge config root. `params.yaml` is this tree composed (`make params`); DVC stages read
# params.yaml, standalone runs (`python -m stages.NAME key=value`) compose this tree.
defaults:
  - task: box_lift
  - robot: g1
  - sim: default
  - control: default
  - scene_check: default
  - render_dataset: default
  - source_demo: default
  - annotate_skills: default
  - generate_demos: default
  - export_groot: default
  - train_dit: default
  - train_policy: default
  - train_tracker: default
  - evaluate: default
  - report: default
  - profile: default  # last, so a profile overrides any stage's settings
  - _self_
  - override hydra/job_logging: stdout

seed: 0
artifacts_root: artifacts
# What DVC stages declare for the task besides task.name: one short column in `dvc exp show`
# that changes with any task value (pipeline/config/digest.py).
task_digest: ${hoiforge.digest:${task}}

hydra:
  output_subdir: null
  job_logging:
    root:
      level: WARNING  # libraries' INFO records (LeRobot's "Using video codec") are not a stage's output
  run:
    dir: .
  sweep:
    dir: artifacts/sweeps/${hydra.job.name}
    subdir: ${hydra.job.override_dirname}
  job:
    chdir: false
    config:
      override_dirname:
        # Shards of one generation run share one sweep folder (one trials/ to merge from).
        exclude_keys: [generate_demos.shard, generate_demos.num_shards, generate_demos.num_workers]
