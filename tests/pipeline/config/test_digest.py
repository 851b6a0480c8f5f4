"""task_digest: DVC stages declare the task as task.name + a digest of the whole task tree."""

from __future__ import annotations

import tempfile
from pathlib import Path

import yaml

from pipeline.config.compose import compose
from pipeline.config.digest import tree_digest
from pipeline.paths import CONF_DIR, PROJECT_ROOT


def dvc_composed(*overrides: str) -> dict:
    """What `dvc exp run -S ...` writes to params.yaml (DVC's own Hydra helper and plugin scan)."""
    from dvc.utils.hydra import compose_and_dump

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "params.yaml"
        compose_and_dump(out, str(CONF_DIR), None, "config", str(PROJECT_ROOT), list(overrides))
        return yaml.safe_load(out.read_text())


def test_the_digest_follows_every_task_value_and_nothing_else():
    base = dvc_composed()
    assert base["task_digest"] == tree_digest(base["task"]) and len(base["task_digest"]) == 12
    horizon = dvc_composed("task.horizon_s=31")
    assert horizon["task_digest"] != base["task_digest"]
    assert dvc_composed("task=push_button")["task_digest"] != base["task_digest"]
    assert dvc_composed("scene_check.episodes=7")["task_digest"] == base["task_digest"]
    # A stage run by hand composes the same value.
    assert compose(["task.horizon_s=31"]).task_digest == horizon["task_digest"]


def test_stages_declare_the_task_by_name_and_digest():
    stages = yaml.safe_load((PROJECT_ROOT / "dvc.yaml").read_text())["stages"]
    for name, stage in stages.items():
        params = stage.get("params", [])
        assert "task" not in params, f"{name}: declare task.name + task_digest, not the task tree"
        if "task_digest" in params:
            assert "task.name" in params, name
    assert "task_digest" in stages["scene_check"]["params"]
