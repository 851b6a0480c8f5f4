# The hoiforge DAG. Paths follow pipeline/artifacts/paths.py (a test checks they agree);
# each stage reads params.yaml (composed from conf/) and lists only the top-level keys it reads.
stages:
  fetch_model:
    cmd: python scripts/fetch_g1.py --params params.yaml
    deps:
      - scripts/fetch_g1.py
    params:
      - robot.model
    outs:
      - assets/g1
  scene_check:
    cmd: python -m stages.scene_check --params params.yaml
    deps:
      - stages/scene_check.py
      - stages/runner.py
      - pipeline/__init__.py
      - pipeline/errors.py
      - pipeline/paths.py
      - pipeline/spatial.py
      - pipeline/config
      - pipeline/robot
      - pipeline/task
      - pipeline/sim
      - pipeline/control
      - pipeline/artifacts
      - assets/g1
    params:
      - artifacts_root
      - seed
      - task
      - robot
      - sim
      - scene_check
    outs:
      - artifacts/${task.name}/scene_check/episodes
    metrics:
      - artifacts/${task.name}/scene_check/metrics.json:
          cache: false
    plots:
      - artifacts/${task.name}/scene_check/plots/pelvis_height.csv:
          cache: false
          x: t
          y: pelvis_z
          title: Pelvis height while holding the home pose
  render_dataset:
    cmd: python -m stages.render_dataset --params params.yaml
    deps:
      - stages/render_dataset.py
      - stages/runner.py
      - pipeline/__init__.py
      - pipeline/errors.py
      - pipeline/paths.py
      - pipeline/spatial.py
      - pipeline/config
      - pipeline/robot
      - pipeline/task
      - pipeline/sim
      - pipeline/control
      - pipeline/artifacts
      - assets/g1
      - artifacts/${task.name}/scene_check/episodes
    params:
      - artifacts_root
      - task
      - robot
      - sim
      - render_dataset
    outs:
      - artifacts/${task.name}/render_dataset/lerobot
    metrics:
      - artifacts/${task.name}/render_dataset/stats.json:
          cache: false
  source_demo:
    cmd: python -m stages.source_demo --params params.yaml
    deps:
      - stages/source_demo.py
      - stages/runner.py
      - pipeline/__init__.py
      - pipeline/errors.py
      - pipeline/paths.py
      - pipeline/spatial.py
      - pipeline/config
      - pipeline/robot
      - pipeline/task
      - pipeline/sim
      - pipeline/control
      - pipeline/artifacts
      - pipeline/sources
      - assets/g1
    params:
      - artifacts_root
      - task
      - robot
      - sim
      - control
      - source_demo
    outs:
      - artifacts/${task.name}/source/episode.mcap
    metrics:
      - artifacts/${task.name}/source/metrics.json:
          cache: false
  annotate_skills:
    cmd: python -m stages.annotate_skills --params params.yaml
    deps:
      - stages/annotate_skills.py
      - stages/runner.py
      - pipeline/__init__.py
      - pipeline/errors.py
      - pipeline/paths.py
      - pipeline/spatial.py
      - pipeline/config
      - pipeline/robot
      - pipeline/task
      - pipeline/sim
      - pipeline/skills
      - pipeline/artifacts
      - assets/g1
      - artifacts/${task.name}/source/episode.mcap
    params:
      - artifacts_root
      - task
      - robot
      - sim
      - annotate_skills
    outs:
      - artifacts/${task.name}/annotate_skills/skills.json
      - artifacts/${task.name}/annotate_skills/episode.mcap
  generate_demos:
    cmd: python -m stages.generate_demos --params params.yaml
    deps:
      - stages/generate_demos.py
      - stages/runner.py
      - pipeline/__init__.py
      - pipeline/errors.py
      - pipeline/paths.py
      - pipeline/spatial.py
      - pipeline/config
      - pipeline/robot
      - pipeline/task
      - pipeline/sim
      - pipeline/control
      - pipeline/generate
      - pipeline/skills
      - pipeline/artifacts
      - assets/g1
      - artifacts/${task.name}/annotate_skills/skills.json
      - artifacts/${task.name}/annotate_skills/episode.mcap
    params:
      - artifacts_root
      - task
      - robot
      - sim
      - control
      - generate_demos
    outs:
      # Per-trial results survive an interrupted run (resume); a settings change resets them.
      - artifacts/${task.name}/generate_demos/trials:
          persist: true
      - artifacts/${task.name}/generate_demos/episodes
      - artifacts/${task.name}/generate_demos/lerobot
    metrics:
      - artifacts/${task.name}/generate_demos/stats.json:
          cache: false
    plots:
      - artifacts/${task.name}/generate_demos/plots/trials.csv:
          cache: false
          x: trial
          y: sim_s
          title: Simulated seconds per generation trial
  train_dit:
    # One DiT on the selected task's episodes (train_dit.source_stage) plus
    # train_dit.extra_sources; DVC tracks the selected task's episodes only (docs/hoi.md).
    cmd: python -m stages.train_dit --params params.yaml
    deps:
      - stages/train_dit.py
      - stages/runner.py
      - pipeline/__init__.py
      - pipeline/errors.py
      - pipeline/paths.py
      - pipeline/spatial.py
      - pipeline/config
      - pipeline/robot
      - pipeline/task
      - pipeline/sim
      - pipeline/hoi
      - pipeline/metrics
      - pipeline/artifacts
      - assets/g1
      - artifacts/${task.name}/${train_dit.source_stage}/episodes
    params:
      - artifacts_root
      - seed
      - task.name
      - robot
      - sim
      - train_dit
    outs:
      # A run with more steps resumes from the checkpoint when the rest matches (fingerprint).
      - artifacts/${train_dit.group}/train_dit/checkpoint.pt:
          persist: true
      - artifacts/${train_dit.group}/train_dit/eval
    metrics:
      - artifacts/${train_dit.group}/train_dit/metrics.json:
          cache: false
    plots:
      - artifacts/${train_dit.group}/train_dit/dvclive/plots/metrics/train/loss.tsv:
          cache: false
          persist: true
          x: step
          y: loss
          title: train_dit training loss (x0 L1, normalized)
