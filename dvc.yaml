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
