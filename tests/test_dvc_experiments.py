"""`dvc exp show` compares experiments: two queued scene_check experiments with different params,
in a scratch git repository on the smoke profile, each with its own metrics in its commit.

Long (a minute or two): marked slow.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import copy_project, run_in

pytestmark = pytest.mark.slow
DVC = str(Path(sys.executable).parent / "dvc")
GIT = ["git", "-c", "user.email=ci@hoiforge", "-c", "user.name=ci"]


def rows(show: list[dict]):
    """Every row of `dvc exp show --json`: baselines and their experiments."""
    for row in show:
        yield row
        for exp in row.get("experiments") or []:
            yield from rows(exp.get("revs", []))


def test_two_queued_experiments_each_record_their_metrics(tmp_path):
    repo = copy_project(tmp_path / "project")
    run_in(repo, sys.executable, "scripts/compose_params.py", "profile=smoke", check=True)
    for cmd in (["init", "-q"], ["add", "-A"], ["commit", "-qm", "init"]):
        subprocess.run([*GIT, *cmd], cwd=repo, check=True, capture_output=True)
    # The committed lock's fetch_model is current; its output goes to the cache so that the
    # queue's fresh workspaces check the model out instead of fetching it.
    run_in(repo, DVC, "commit", "--force", "fetch_model", check=True)
    for duration in ("0.4", "0.6"):
        run_in(repo, DVC, "exp", "run", "--queue", "scene_check", "-S", "profile=smoke",
               "-S", f"scene_check.duration_s={duration}", check=True)  # fmt: skip
    proc = run_in(repo, DVC, "exp", "run", "--run-all", check=True)
    assert "Running stage 'fetch_model'" not in proc.stdout + proc.stderr
    show = json.loads(run_in(repo, DVC, "exp", "show", "--json", check=True).stdout)
    found = {}
    for row in rows(show):
        data = row.get("data") or {}
        params = data.get("params", {}).get("params.yaml", {}).get("data", {})
        metrics = data.get("metrics", {}).get("artifacts/box_lift/scene_check/metrics.json", {})
        if row.get("name") and "data" in metrics:
            found[params["scene_check"]["duration_s"]] = (row["rev"], metrics["data"])
    assert set(found) == {0.4, 0.6}, show
    for duration, (rev, metrics) in found.items():
        assert metrics["task"] == "box_lift" and metrics["stood_rate"] == 1.0
        # The metrics are in the experiment's commit, not only in a workspace.
        committed = subprocess.run(
            ["git", "show", f"{rev}:artifacts/box_lift/scene_check/metrics.json"],
            cwd=repo, check=True, capture_output=True, text=True,
        ).stdout  # fmt: skip
        # (exp show keeps the scalar metrics; the file also has a per-episode list)
        assert {k: v for k, v in json.loads(committed).items() if k in metrics} == metrics, duration
    assert found[0.4][1]["max_base_drift_m"] != found[0.6][1]["max_base_drift_m"]
