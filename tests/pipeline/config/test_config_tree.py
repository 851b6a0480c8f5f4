"""The config tree: every option composes and validates; params.yaml is conf/ composed."""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest
import yaml
from omegaconf import OmegaConf

from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.validate import validate
from pipeline.errors import ConfigError
from pipeline.paths import CONF_DIR, PROJECT_ROOT
from tests.conftest import load_config

GROUPS = sorted(p.name for p in CONF_DIR.iterdir() if p.is_dir())
OPTIONS = [(g, p.stem) for g in GROUPS for p in sorted((CONF_DIR / g).glob("*.yaml"))]


def test_groups_present():
    assert {"task", "profile", "robot", "sim", "scene_check", "render_dataset"} <= set(GROUPS)
    assert {o for g, o in OPTIONS if g == "profile"} == {"smoke", "default", "paper"}


@pytest.mark.parametrize(("group", "option"), OPTIONS, ids=[f"{g}={o}" for g, o in OPTIONS])
def test_every_option_composes_and_validates(group, option):
    cfg = load_config(f"{group}={option}")
    if group == "task":
        assert cfg.task.name == option
    if group == "profile":
        assert cfg.profile_name == option


def test_default_task_is_box_lift():
    assert load_config().task.name == "box_lift"


def test_params_yaml_is_conf_composed():
    from scripts.compose_params import composed_text

    committed = (PROJECT_ROOT / "params.yaml").read_text()
    assert committed == composed_text([]), "params.yaml is stale: run `make params`"


@pytest.mark.parametrize("task", ["push_button", "box_lift"])
def test_dvc_set_param_task_yields_full_validated_task(task):
    """`dvc exp run -S task=NAME` composes through DVC's own Hydra helper."""
    from dvc.utils.hydra import compose_and_dump

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "params.yaml"
        compose_and_dump(out, str(CONF_DIR), None, "config", str(PROJECT_ROOT), [f"task={task}"])
        cfg = validate(OmegaConf.load(out), "params.yaml")
    assert cfg.task.name == task
    assert cfg.task.fixtures and cfg.task.skills


def test_fetch_script_reads_the_same_model_both_ways():
    params = yaml.safe_load((PROJECT_ROOT / "params.yaml").read_text())
    conf = yaml.safe_load((CONF_DIR / "robot" / "g1.yaml").read_text())
    assert params["robot"]["model"] == conf["model"]


def test_dvc_yaml_paths_follow_the_artifact_contract():
    dvc = yaml.safe_load((PROJECT_ROOT / "dvc.yaml").read_text())["stages"]
    cfg = load_config()
    paths = ArtifactPaths.from_config("artifacts", "${task.name}")

    def rel(p: Path) -> str:
        return str(p.relative_to(PROJECT_ROOT))

    assert dvc["scene_check"]["outs"] == [rel(paths.scene_check.episodes)]
    assert list(dvc["scene_check"]["metrics"][0]) == [rel(paths.scene_check.metrics)]
    assert list(dvc["scene_check"]["plots"][0]) == [rel(paths.scene_check.plots)]
    assert dvc["render_dataset"]["outs"] == [rel(paths.render_dataset.dataset)]
    assert rel(paths.scene_check.episodes) in dvc["render_dataset"]["deps"]
    assert list(dvc["render_dataset"]["metrics"][0]) == [rel(paths.render_dataset.stats)]
    assert cfg.artifacts_root == "artifacts"


def test_dvc_yaml_train_dit_follows_the_artifact_contract():
    stage = yaml.safe_load((PROJECT_ROOT / "dvc.yaml").read_text())["stages"]["train_dit"]
    out = ArtifactPaths.from_config("artifacts", "${train_dit.group}").train_dit
    src = ArtifactPaths.from_config("artifacts", "${task.name}")

    def rel(p: Path) -> str:
        return str(p.relative_to(PROJECT_ROOT))

    # The selected task's episodes of train_dit.source_stage (an episodes folder of any stage).
    episodes = rel(src.generate_demos.episodes).replace("generate_demos", "${train_dit.source_stage}")
    assert episodes in stage["deps"]
    outs = [next(iter(o)) if isinstance(o, dict) else o for o in stage["outs"]]
    assert outs == [rel(out.checkpoint), rel(out.evaluation)]
    assert list(stage["metrics"][0]) == [rel(out.metrics)]
    assert list(stage["plots"][0]) == [rel(out.live / "plots" / "metrics" / "train" / "loss.tsv")]
    # Both defaults resolve to the selected task, as the smoke DVC test relies on.
    cfg = load_config("task=push_button")
    assert cfg.train_dit.group == "push_button" and cfg.train_dit.source_stage == "generate_demos"
    assert cfg.train_dit.extra_sources == []


def test_stage_params_are_top_level_keys_of_the_config():
    dvc = yaml.safe_load((PROJECT_ROOT / "dvc.yaml").read_text())["stages"]
    keys = set(yaml.safe_load((PROJECT_ROOT / "params.yaml").read_text()))
    for name, stage in dvc.items():
        for p in stage.get("params", []):
            assert p.split(".")[0] in keys, f"{name}: param {p}"
        if name not in ("fetch_model",):
            assert name in stage["params"], f"{name} must read its own config group"


def _base():
    from pipeline.config.compose import compose

    return compose([])


def test_unknown_key_names_file_and_key():
    cfg = _base()
    cfg.scene_check = {**cfg.scene_check, "bogus": 1}
    with pytest.raises(ConfigError, match=r"params.yaml: key 'scene_check.bogus': unknown key"):
        validate(cfg, "params.yaml")


def test_wrong_type_names_key():
    cfg = _base()
    cfg.scene_check.episodes = "many"
    with pytest.raises(ConfigError, match=r"key 'scene_check.episodes'.*could not be converted"):
        validate(cfg, "params.yaml")


def test_missing_value_names_key():
    cfg = _base()
    del cfg.sim["physics_hz"]
    with pytest.raises(ConfigError, match=r"key 'sim.physics_hz': missing value"):
        validate(cfg, "params.yaml")


def test_error_inside_task_lists_names_task_file_and_index():
    cfg = _base()
    cfg.task.objects[0].placement.bogus = 1
    with pytest.raises(ConfigError, match=r"tasks/box_lift.yaml: key 'task.objects\[0\].placement.bogus'"):
        validate(cfg, "params.yaml")


def test_errors_are_one_line():
    cfg = _base()
    cfg.sim.physics_hz = "fast"
    with pytest.raises(ConfigError) as info:
        validate(cfg, "params.yaml")
    assert "\n" not in str(info.value)
