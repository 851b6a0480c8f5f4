"""The config tree: every option composes and validates; params.yaml is conf/ composed."""

from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path

import pytest
import yaml
from omegaconf import OmegaConf

from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.validate import validate
from pipeline.errors import ConfigError, HoiforgeError
from pipeline.paths import CONF_DIR, PROJECT_ROOT
from tests.conftest import load_config

# The groups of the root defaults list (conf/render is composed inside stage groups instead).
_ROOT_DEFAULTS = yaml.safe_load((CONF_DIR / "config.yaml").read_text())["defaults"]
GROUPS = sorted(k for d in _ROOT_DEFAULTS if isinstance(d, dict) for k in d if not k.startswith("override "))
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


def test_both_datasets_render_from_the_one_render_group():
    render = yaml.safe_load((CONF_DIR / "render" / "default.yaml").read_text())
    cfg = load_config()
    assert dataclasses.asdict(cfg.render_dataset) == dataclasses.asdict(cfg.generate_demos.render) == render
    # The render_dataset keys stay where they were (README commands, sweeps) and override one stage only.
    cfg = load_config("render_dataset.image_height=32", "generate_demos.render.cameras=[ego,ego]")
    assert cfg.render_dataset.image_height == 32 and cfg.generate_demos.render.image_height == render["image_height"]
    assert cfg.generate_demos.render.cameras == ["ego", "ego"] and cfg.render_dataset.cameras == render["cameras"]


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


def _set(path: str, value):
    def mutate(cfg):
        parent, _, leaf = path.rpartition(".")
        node = OmegaConf.select(cfg, parent)
        if leaf.endswith("]"):
            leaf, index = leaf[:-1].split("[")
            node[leaf][int(index)] = value
        else:
            node[leaf] = value

    return mutate


NAN, INF = float("nan"), float("inf")


@pytest.mark.parametrize(
    ("key", "value", "where", "reason"),
    [
        ("task.objects[0].placement.pos[2]", NAN, "tasks/box_lift.yaml", "not a finite number (nan)"),
        ("task.fixtures[0].placement.yaw_deg", INF, "tasks/box_lift.yaml", "not a finite number (inf)"),
        ("task.fixtures[0].geoms[0].size[1]", INF, "tasks/box_lift.yaml", "not a finite number"),
        ("task.objects[0].mass", NAN, "tasks/box_lift.yaml", "not a finite number"),
        ("task.objects[0].mass", -1.5, "tasks/box_lift.yaml", "must be > 0 (got -1.5)"),
        ("task.objects[0].density", 0.0, "tasks/box_lift.yaml", "must be > 0"),
        ("task.horizon_s", 0.0, "tasks/box_lift.yaml", "must be > 0"),
        ("task.objects[0].geoms[0].size", [0.1], "tasks/box_lift.yaml", "a box takes 3 size value(s), got 1"),
        ("task.objects[0].geoms[0].size", [0.1, -0.1, 0.1], "tasks/box_lift.yaml", "sizes must be > 0"),
        ("task.objects[0].randomize.x", [0.01, -0.01], "tasks/box_lift.yaml", "low > high (got [0.01, -0.01])"),
        ("task.objects[0].randomize.yaw_deg", [1.0], "tasks/box_lift.yaml", "expected [low, high], got 1"),
        ("generate_demos.num_demos", 0, "conf/generate_demos/default.yaml", "must be > 0 (got 0)"),
        ("generate_demos.max_trials", -3, "conf/generate_demos/default.yaml", "must be > 0 (got -3)"),
        ("generate_demos.num_workers", 0, "conf/generate_demos/default.yaml", "must be > 0"),
        ("generate_demos.shard", 1, "conf/generate_demos/default.yaml", "must be < num_shards (1), got 1"),
        ("generate_demos.motion_noise", NAN, "conf/generate_demos/default.yaml", "not a finite number"),
        ("generate_demos.init_noise.joint", -0.1, "conf/generate_demos/default.yaml", "must be >= 0.0"),
        ("scene_check.episodes", 0, "conf/scene_check/default.yaml", "must be > 0"),
        ("scene_check.duration_s", -1.0, "conf/scene_check/default.yaml", "must be > 0"),
        ("train_dit.train.batch_size", 0, "conf/train_dit/default.yaml", "must be > 0"),
        ("train_dit.train.ema_decay", 1.5, "conf/train_dit/default.yaml", "must be in [0.0, 1.0]"),
        ("train_dit.sampling.init_strength", 0.0, "conf/train_dit/default.yaml", "must be in (0.0, 1.0]"),
        ("train_dit.window.overlap", 8, "conf/train_dit/default.yaml", "must be < keys (8), got 8"),
        ("train_dit.data.holdout_every", 0, "conf/train_dit/default.yaml", "must be > 0"),
        ("sim.physics_hz", 0, "conf/sim/default.yaml", "must be > 0"),
        ("control.locomotion.stand.pelvis_height_range", [0.8, 0.4], "conf/control/locomotion/default.yaml",
         "low > high"),
        ("source_demo.kind", "video", "conf/source_demo/default.yaml",
         "Invalid value 'video', expected one of [scripted, npz, lerobot]"),
        ("train_dit.sampling.init", "nearest", "conf/train_dit/default.yaml", "expected one of [noise, retrieval]"),
        ("train_dit.sampling.init_timing", "mixed", "conf/train_dit/default.yaml",
         "expected one of [model, retrieval, matched]"),
        ("train_dit.sampling.sampler", "euler", "conf/train_dit/default.yaml", "expected one of [ddpm, ddim]"),
        ("train_dit.diffusion.schedule", "sigmoid", "conf/train_dit/default.yaml", "expected one of [cosine, linear]"),
        ("train_dit.train.lr_schedule", "step", "conf/train_dit/default.yaml", "expected one of [constant, cosine]"),
        ("train_dit.data.normalize", "global", "conf/train_dit/default.yaml", "expected one of [per_task, shared]"),
        ("train_dit.keyactions.contact_mode", "cubic", "conf/train_dit/default.yaml", "expected one of [hold, linear]"),
        ("sim.integrator", "rk45", "conf/sim/default.yaml", "expected one of [euler, implicitfast, rk4]"),
        ("train_dit.text.encoder", "bert", "conf/train_dit/default.yaml", "unknown text encoder 'bert' (registered"),
        ("control.locomotion.solver.contact.model", "soft", "conf/control/locomotion/default.yaml",
         "expected one of [hybrid, corners, planar]"),
        ("task.objects[0].geoms[0].type", "cone", "tasks/box_lift.yaml", "Invalid value 'cone'"),
        ("task.objects[0].solimp", [0.9, 0.95], "tasks/box_lift.yaml", "needs 5 values"),
    ],
)  # fmt: skip
def test_bad_values_name_file_key_and_value(key, value, where, reason):
    from pipeline.config.compose import compose

    cfg, choices = compose(["profile=smoke"], return_choices=True)
    _set(key, value)(cfg)
    with pytest.raises(ConfigError) as info:
        validate(cfg, "conf/", choices=choices)
    message = str(info.value)
    assert message.startswith(f"{where}: key '{key}': ") and reason in message, message


def test_an_imported_source_demo_needs_its_path():
    from pipeline.config.compose import compose

    cfg, choices = compose(["profile=smoke", "source_demo.kind=npz"], return_choices=True)
    with pytest.raises(ConfigError, match=r"^conf/source_demo/default.yaml: key 'source_demo.path': kind 'npz' needs"):
        validate(cfg, "conf/", choices=choices)


def test_bad_value_in_an_override_names_the_override():
    from pipeline.config.compose import compose

    override = "generate_demos.settle_s=-inf"
    cfg, choices = compose(["profile=smoke", override], return_choices=True)
    expected = rf"^command line override '{override}': key 'generate_demos.settle_s': not a finite number"
    with pytest.raises(ConfigError, match=expected):
        validate(cfg, "conf/", choices=choices, overrides=[override])


@pytest.mark.parametrize(
    ("skills", "reason"),
    [
        ([{"name": "a", "after": ["b"]}, {"name": "b", "after": ["a"]}], "precedence cycle among a, b"),
        ([{"name": "a", "after": ["a"]}], "precedence cycle among a"),
        ([{"name": "a"}, {"name": "b", "after": ["z"]}], "skills[1] (b): unknown skill 'z'"),
        ([{"name": "a", "concurrent_with": ["q"]}], "skills[0] (a): unknown skill 'q'"),
        ([{"name": "a"}, {"name": "a"}], "duplicate skill names"),
        ([{"name": "a", "after": ["b"], "concurrent_with": ["b"]}, {"name": "b"}], "both after and concurrent"),
    ],
    ids=["cycle", "self-loop", "unknown-after", "unknown-concurrent", "duplicate", "after-and-concurrent"],
)
def test_skill_graph_is_checked_when_the_task_loads(skills, reason):
    cfg = _base()
    cfg.task.skills = [{"end_effectors": ["left_palm"], "object": "box", **s} for s in skills]
    with pytest.raises(HoiforgeError, match=r"^tasks/box_lift.yaml: skills") as info:
        validate(cfg, "params.yaml")
    assert reason in str(info.value)


def test_dvc_yaml_evaluate_and_report_follow_the_artifact_contract():
    dvc = yaml.safe_load((PROJECT_ROOT / "dvc.yaml").read_text())["stages"]
    paths = ArtifactPaths.from_config("artifacts", "${task.name}")
    ev = paths.evaluate("${evaluate.policy}")

    def rel(p: Path) -> str:
        return str(p.relative_to(PROJECT_ROOT))

    def names(entries) -> list[str]:
        return [next(iter(o)) if isinstance(o, dict) else o for o in entries]

    stage = dvc["evaluate"]
    assert rel(paths.generate_demos.trials) in stage["deps"]
    # the DAG: evaluate rolls out what train_policy trained
    assert rel(paths.train_policy.policy("${train_policy.policy}").pretrained_model) in stage["deps"]
    assert names(stage["outs"]) == [rel(ev.episodes), rel(ev.videos), rel(ev.eval_info)]
    assert names(stage["metrics"]) == [rel(ev.metrics)]
    assert names(stage["plots"]) == [rel(ev.plots)]
    report = dvc["report"]
    assert {rel(ev.eval_info), rel(ev.videos), rel(paths.generate_demos.stats)} <= set(report["deps"])
    assert names(report["outs"]) == [rel(paths.report.root)]
