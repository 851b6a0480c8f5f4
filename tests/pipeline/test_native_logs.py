"""Native libraries stay quiet in a stage's output; their real warnings still show."""

import os
import subprocess
import sys

from pipeline.native_logs import PLACO_ROUTINE, filtered_native_output
from pipeline.paths import PROJECT_ROOT


def test_routine_lines_are_dropped_and_the_rest_kept(capfd):
    with filtered_native_output(PLACO_ROUTINE):
        os.write(1, b"Loading model: /somewhere/g1.xml\n")  # what C++ code writes, below Python
        os.write(2, b"WARNING: Robot has the following self collisions in neutral position:\n")
        os.write(2, b"  -pelvis_0 collides with left_hip_roll_link_0\n")
        os.write(2, b"placo: a real problem\n")
    out, err = capfd.readouterr()
    assert out == ""
    assert err.splitlines() == ["placo: a real problem"]


def test_loading_placo_prints_nothing(capfd, scenes):
    from pipeline.control.placo_model import load_placo_robot

    cfg, _ = scenes("box_lift")
    robot = load_placo_robot(cfg.robot)
    assert robot.model.nq > 0
    assert capfd.readouterr() == ("", "")


SCRIPT = """
import numpy as np
from pipeline.native_logs import quiet_native_logs
quiet_native_logs()
from pipeline.artifacts.lerobot_io import LeRobotWriter, features_for
features = features_for(["a"], ["b"], {"ego": (32, 32)}, video=True)
rng = np.random.default_rng(0)
with LeRobotWriter(__import__("sys").argv[1], "local/quiet", 25, features, use_videos=True) as w:
    for _ in range(2):
        w.add_episode({"observation.state": np.zeros((10, 1), np.float32), "action": np.zeros((10, 1), np.float32),
                       "observation.images.ego": rng.integers(0, 255, (10, 32, 32, 3), dtype=np.uint8)}, task="t")
"""


def test_writing_av1_videos_prints_nothing(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("SVT_LOG", "HF_DATASETS_DISABLE_PROGRESS_BARS")}
    env["HF_HUB_OFFLINE"] = "1"
    proc = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp_path / "ds")], cwd=PROJECT_ROOT, env=env,
                          capture_output=True, text=True, timeout=600)  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert (tmp_path / "ds" / "meta" / "info.json").exists()
    assert (proc.stdout, proc.stderr) == ("", "")


def test_a_stage_shows_library_warnings_but_not_their_info(tmp_path):
    """Hydra's job logging prints to stdout: at INFO it printed LeRobot's "Using video codec"
    once per episode. A stage run by hand shows warnings only."""
    probe = (
        "import logging\n"
        "from stages.runner import run_stage\n"
        "def run(cfg, paths):\n"
        "    logging.getLogger('lerobot').info('routine')\n"
        "    logging.info('routine')\n"
        "    logging.warning('a real warning')\n"
        "    print('probe: done')\n"
        "run_stage('probe', run)\n"
    )
    env = {**os.environ, "HF_HUB_OFFLINE": "1"}
    proc = subprocess.run([sys.executable, "-c", probe, "task=box_lift", "profile=smoke",
                           f"artifacts_root={tmp_path}"], cwd=PROJECT_ROOT, env=env, capture_output=True,
                          text=True, timeout=300)  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "routine" not in proc.stdout + proc.stderr
    assert "a real warning" in proc.stdout + proc.stderr and "probe: done" in proc.stdout
