"""The pipeline under DVC, in a scratch git repository: repro, no-op repro, experiments with
-S, a queued sweep, and that a conf/ change re-runs only the stages that read it.

Long (minutes): marked slow; CI runs it on the smoke profile.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from tests.conftest import copy_project, run_in

pytestmark = pytest.mark.slow
DVC = str(Path(sys.executable).parent / "dvc")
PY = sys.executable


def ran(proc) -> set[str]:
    return set(re.findall(r"Running stage '([^']+)'", proc.stdout + proc.stderr))


@pytest.fixture(scope="module")
def repo(tmp_path_factory) -> Path:
    project = copy_project(tmp_path_factory.mktemp("dvc") / "project")
    # The scratch repo starts on the smoke profile so every run stays short.
    run_in(project, PY, "scripts/compose_params.py", "profile=smoke", check=True)
    for cmd in (
        ["git", "init", "-q"],
        ["git", "-c", "user.email=ci@hoiforge", "-c", "user.name=ci", "add", "-A"],
        ["git", "-c", "user.email=ci@hoiforge", "-c", "user.name=ci", "commit", "-qm", "init"],
    ):
        subprocess.run(cmd, cwd=project, check=True, capture_output=True)
    # The committed lock's fetch_model is current (the model is in place): cache its output so
    # that the queue's fresh workspaces check it out rather than fetch it.
    run_in(project, DVC, "commit", "--force", "fetch_model", check=True)
    return project


def commit(repo: Path, message: str) -> None:
    for cmd in (["add", "-A"], ["commit", "-qm", message]):
        subprocess.run(
            ["git", "-c", "user.email=ci@hoiforge", "-c", "user.name=ci", *cmd],
            cwd=repo,
            check=True,
            capture_output=True,
        )


def test_repro_then_noop(repo):
    first = run_in(repo, DVC, "repro", check=True)
    # Every stage runs but fetch_model: it is current in the committed dvc.lock and the model is in
    # place, so a checkout with the model does not fetch it again.
    stages = set(yaml.safe_load((repo / "dvc.yaml").read_text())["stages"])
    assert {"scene_check", "render_dataset", "generate_demos", "train_dit"} < stages
    assert ran(first) == stages - {"fetch_model"}
    stats = json.loads((repo / "artifacts/box_lift/generate_demos/stats.json").read_text())
    assert stats["accepted"] == stats["requested"] == 2
    metrics = json.loads((repo / "artifacts/box_lift/scene_check/metrics.json").read_text())
    assert metrics["episodes"] == 1 and metrics["stood_rate"] == 1.0
    from pipeline.artifacts.lerobot_io import open_lerobot_dataset

    ds = open_lerobot_dataset(repo / "artifacts/box_lift/render_dataset/lerobot")
    assert ds.meta.total_episodes == 1 and "observation.images.ego" in ds.features
    assert ds[0]["action"].shape[0] == 23
    # The DiT on the task's generated demos: one trained on, one held out.
    summary = json.loads((repo / "artifacts/box_lift/train_dit/metrics.json").read_text())
    assert summary["data"]["episodes"] == {"box_lift": {"train": 1, "held_out": 1}}
    assert {"model", "nearest_neighbour", "mean_trajectory"} <= set(summary["tasks"]["box_lift"])
    # The DAG evaluates the policy train_policy trained (the smoke profile's: a few steps, so
    # its success is not asserted), in closed loop from that pretrained_model/.
    trained = json.loads((repo / "artifacts/box_lift/evaluate/flow/eval_info.json").read_text())
    assert trained["policy"]["type"] == "flow" and trained["episodes"] == 2
    assert trained["policy"]["checkpoint"].endswith("train_policy/flow/pretrained_model")
    # The replay policy in closed loop succeeds exactly where generation did (the harness check),
    # run by hand beside the DAG.
    run_in(repo, PY, "-m", "stages.evaluate", "profile=smoke", "evaluate.policy=replay", check=True)
    info = json.loads((repo / "artifacts/box_lift/evaluate/replay/eval_info.json").read_text())
    trials = [json.loads((repo / f"artifacts/box_lift/generate_demos/trials/trial_{i:06d}.json").read_text())
              for i in range(info["episodes"])]  # fmt: skip
    assert [e["success"] for e in info["per_episode"]] == [t["accepted"] for t in trials]
    assert "Closed-loop policy success" in (repo / "artifacts/report/report.html").read_text()
    second = run_in(repo, DVC, "repro", check=True)
    assert ran(second) == set()
    assert "up to date" in second.stdout
    commit(repo, "repro")


def test_conf_change_reruns_only_the_stages_that_read_it(repo):
    smoke = repo / "conf/profile/smoke.yaml"
    text = smoke.read_text()
    assert "render_dataset:\n  image_height: 64" in text
    smoke.write_text(text.replace("render_dataset:\n  image_height: 64", "render_dataset:\n  image_height: 48"))
    run_in(repo, PY, "scripts/compose_params.py", "profile=smoke", check=True)
    proc = run_in(repo, DVC, "repro", check=True)
    assert ran(proc) == {"render_dataset"}
    commit(repo, "smaller images")


# Every stage but train_tracker: the tracker needs a free-jointed interaction object, and
# push_button's button is part of a fixture (docs/tracker.md, "Limits").
NO_TRACKER = ["scene_check", "render_dataset", "export_groot", "train_dit", "evaluate", "report"]


def test_exp_run_set_param_task(repo):
    proc = run_in(repo, DVC, "exp", "run", *NO_TRACKER, "-S", "task=push_button", "-S", "profile=smoke", check=True)
    assert {"scene_check", "render_dataset", "train_dit"} <= ran(proc)
    assert (repo / "artifacts/push_button/train_dit/checkpoint.pt").is_file()
    metrics = json.loads((repo / "artifacts/push_button/scene_check/metrics.json").read_text())
    assert metrics["task"] == "push_button" and metrics["stood_rate"] == 1.0
    params = (repo / "params.yaml").read_text()
    assert "name: push_button" in params and "button_press" in params


def test_exp_run_set_param_profile(repo):
    proc = run_in(
        repo,
        DVC,
        "exp",
        "run",
        "-S",
        "profile=default",
        "-S",
        "scene_check.episodes=1",
        "-S",
        "scene_check.duration_s=0.5",
        "-S",
        "generate_demos.num_demos=1",
        "-S",
        "train_dit.train.steps=20",
        "-S",
        "train_policy.train.steps=2",
        "-S",
        "train_policy.train.batch_size=2",
        "-S",
        "train_policy.val_episodes=0",
        "-S",
        "evaluate.episodes=1",
        "-S",
        "evaluate.video.count=0",
        check=True,
    )
    assert "scene_check" in ran(proc)
    assert "profile_name: default" in (repo / "params.yaml").read_text()


def test_queued_sweep(repo):
    run_in(
        repo,
        DVC,
        "exp",
        "run",
        "--queue",
        "-S",
        "profile=smoke",
        "-S",
        "scene_check.duration_s=0.4,0.6",
        check=True,
    )
    run_in(repo, DVC, "queue", "start", "--jobs", "1", check=True)
    import time

    deadline = time.time() + 600
    while time.time() < deadline:
        status = run_in(repo, DVC, "queue", "status").stdout
        if "Queued" not in status and "Running" not in status:
            break
        time.sleep(3)
    status = run_in(repo, DVC, "queue", "status").stdout
    assert status.count("Success") >= 2, status
    show = run_in(repo, DVC, "exp", "show", "--json", check=True).stdout
    assert "0.4" in show and "0.6" in show
