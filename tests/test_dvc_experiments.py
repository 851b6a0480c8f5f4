"""`dvc exp show` compares experiments: two queued scene_check experiments with different params,
in a scratch git repository on the smoke profile, each with its own metrics in its commit.

The experiments are long (minutes): marked slow. The .gitignore check is quick.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import copy_project, run_in

DVC = str(Path(sys.executable).parent / "dvc")
GIT = ["git", "-c", "user.email=ci@hoiforge", "-c", "user.name=ci"]


def declared(kind: str) -> list[str]:
    """The paths dvc.yaml declares as ``kind`` (outs, metrics, plots), with params.yaml's values."""
    import re

    import yaml

    from pipeline.paths import PROJECT_ROOT

    params = yaml.safe_load((PROJECT_ROOT / "params.yaml").read_text())

    def value(match: re.Match) -> str:
        node = params
        for key in match.group(1).split("."):
            node = node[key]
        return str(node)

    stages = yaml.safe_load((PROJECT_ROOT / "dvc.yaml").read_text())["stages"]
    paths = [e if isinstance(e, str) else next(iter(e)) for s in stages.values() for e in s.get(kind, [])]
    return [re.sub(r"\$\{([^}]+)\}", value, p) for p in paths]


@pytest.mark.parametrize("kind", ["metrics", "plots", "outs"])
def test_git_tracks_metrics_and_plots_and_ignores_outputs(kind):
    from pipeline.paths import PROJECT_ROOT

    for path in (p for p in declared(kind) if p.startswith("artifacts/")):
        # A folder output is ignored when the files in it are.
        probe = f"{path}/file" if kind == "outs" and not Path(path).suffix else path
        ignored = subprocess.run(["git", "check-ignore", "-q", "--no-index", probe], cwd=PROJECT_ROOT).returncode == 0
        assert ignored == (kind == "outs"), f"{path}: {'not ' if kind == 'outs' else ''}ignored by .gitignore"


def rows(show: list[dict]):
    """Every row of `dvc exp show --json`: baselines and their experiments."""
    for row in show:
        yield row
        for exp in row.get("experiments") or []:
            yield from rows(exp.get("revs", []))


@pytest.mark.slow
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
