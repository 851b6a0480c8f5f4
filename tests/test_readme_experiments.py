"""The README's experiment queue (Paper tables): every ``dvc exp run --queue`` line's ``-S``
overrides compose, validate and set what they name (DVC's Hydra integration composes the same
``conf/`` with the same overrides)."""

from __future__ import annotations

import shlex

import pytest
import yaml
from omegaconf import OmegaConf

from pipeline.config.compose import compose
from pipeline.config.validate import validate
from pipeline.paths import PROJECT_ROOT


def queued_runs() -> list[list[str]]:
    lines = (PROJECT_ROOT / "README.md").read_text().splitlines()
    runs = []
    for line in (x for x in lines if x.startswith("dvc exp run --queue ")):
        args = shlex.split(line)
        runs.append([args[i + 1] for i, a in enumerate(args) if a == "-S"])
    return runs


def test_the_readme_lists_the_supported_rows():
    runs = queued_runs()
    assert len(runs) == 4 and all(runs), runs
    keys = {o.split("=", 1)[0] for run in runs for o in run}
    assert {"generate_demos.motion_noise", "generate_demos.collision_check"} <= keys


@pytest.mark.parametrize("overrides", queued_runs(), ids=lambda o: " ".join(o))
def test_each_queued_run_composes_and_sets_its_overrides(overrides):
    cfg, choices = compose(overrides, return_choices=True)
    validate(cfg, "conf/", choices=choices, overrides=overrides)
    default = compose([])
    for override in overrides:
        key, value = override.split("=", 1)
        assert OmegaConf.select(cfg, key) == yaml.safe_load(value), override
        assert OmegaConf.select(default, key) != yaml.safe_load(value) or key == "evaluate.policy", (
            f"{override}: already the default, the row would repeat the baseline"
        )
