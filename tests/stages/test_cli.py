"""Stages run by hand: Hydra overrides, multirun folders, and bad input (one line, non-zero
exit, no partial output)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from tests.conftest import run_in

PY = sys.executable


def _one_line_error(proc, *fragments: str) -> str:
    assert proc.returncode != 0, proc.stdout
    assert "Traceback" not in proc.stderr, proc.stderr
    # Progress bars may precede it; the error itself is exactly one line.
    lines = [ln for ln in proc.stderr.splitlines() if ln.startswith("error: ")]
    assert len(lines) == 1, proc.stderr
    for f in fragments:
        assert f in lines[0], lines[0]
    return lines[0]


def _no_outputs(project: Path) -> None:
    art = project / "artifacts"
    leftovers = [p for p in art.rglob("*") if p.is_file()] if art.exists() else []
    assert not leftovers, leftovers


@pytest.mark.parametrize(
    ("args", "fragments"),
    [
        (["scene_check.bogus=1"], ["unknown config key 'scene_check.bogus'"]),
        (
            ["scene_check.episodes=many"],
            ["command line override 'scene_check.episodes=many'", "could not be converted"],
        ),
        (["task=no_such_task"], ["unknown task 'no_such_task'", "tasks/no_such_task.yaml", "box_lift"]),
        (["--frobnicate"], ["unknown option --frobnicate"]),
        (["-m", "task=box_lift,no_such_task"], ["unknown task 'no_such_task'"]),
    ],
    ids=["unknown-key", "wrong-type", "unknown-task", "unknown-option", "multirun-bad-job"],
)
def test_bad_command_line(project, args, fragments):
    proc = run_in(project, PY, "-m", "stages.scene_check", "profile=smoke", *args)
    _one_line_error(proc, *fragments)
    _no_outputs(project)


@pytest.mark.parametrize(
    ("body", "fragments"),
    [
        (
            "name: broken\nfixtures: [{name: t, placement: {pos: oops}}]\n",
            ["tasks/broken.yaml", "task.fixtures[0].placement.pos"],
        ),
        ("name: broken\n  bad: [indent\n", ["broken"]),
    ],
    ids=["wrong-structure", "yaml-syntax"],
)
def test_malformed_task_yaml(project, body, fragments):
    (project / "tasks" / "broken.yaml").write_text(body)
    proc = run_in(project, PY, "-m", "stages.scene_check", "task=broken", "profile=smoke")
    _one_line_error(proc, *fragments)
    _no_outputs(project)


LIFT_SKILL = "skills:\n  - name: lift_box\n    end_effectors: [left_palm, right_palm]\n    object: box\n"
TWO_SKILLS = (
    "skills:\n"
    "  - {name: a, end_effectors: [left_palm], object: box, after: [b]}\n"
    "  - {name: b, end_effectors: [right_palm], object: box, %s}\n"
)


@pytest.mark.parametrize(
    ("old", "new", "fragments"),
    [
        (None, "", ["tasks/box_lift.yaml", "empty task file"]),
        (
            "size: [0.15, 0.125, 0.1]",
            "size: [0.15, 0.125]",
            ["tasks/box_lift.yaml", "task.objects[0].geoms[0].size", "a box takes 3"],
        ),
        ("pos: [-0.25, 0.0, 0.1005]", "pos: [-0.25, .nan, 0.1005]", ["task.objects[0].placement.pos[1]", "finite"]),
        (LIFT_SKILL, TWO_SKILLS % "after: [a]", ["tasks/box_lift.yaml", "skills", "precedence cycle among a, b"]),
    ],
    ids=["empty", "geom-size-count", "nan-placement", "skill-cycle"],
)
def test_bad_values_in_task(project, old, new, fragments):
    """Caught when the task loads: scene_check (which reads no input) writes nothing. The
    rest of the value checks run in-process: tests/pipeline/config/test_config_tree.py."""
    path = project / "tasks" / "box_lift.yaml"
    text = path.read_text()
    if old is not None:
        assert old in text
    path.write_text(new if old is None else text.replace(old, new, 1))
    proc = run_in(project, PY, "-m", "stages.scene_check", "profile=smoke")
    assert proc.returncode == 2, proc.stderr
    _one_line_error(proc, *fragments)
    _no_outputs(project)


@pytest.mark.parametrize(
    ("stage", "override", "fragments"),
    [
        ("generate_demos", "generate_demos.num_demos=0", ["generate_demos.num_demos", "must be > 0 (got 0)"]),
        ("generate_demos", "generate_demos.motion_noise=nan", ["generate_demos.motion_noise", "finite"]),
        ("train_dit", "train_dit.train.steps=0", ["train_dit.train.steps", "must be > 0"]),
    ],
    ids=["zero-demos", "nan-override", "zero-steps"],
)
def test_bad_values_in_stage_config(project, stage, override, fragments):
    """Checked at validation, before the stage opens its (here absent) inputs."""
    proc = run_in(project, PY, "-m", f"stages.{stage}", "profile=smoke", override)
    assert proc.returncode == 2, proc.stderr
    line = _one_line_error(proc, f"command line override '{override}'", *fragments)
    assert "missing input" not in line
    _no_outputs(project)


def test_unknown_predicate_in_task(project):
    text = (project / "tasks" / "push_button.yaml").read_text()
    (project / "tasks" / "push_button.yaml").write_text(
        text.replace("joint: {name: button_press, max:", "jiont: {name: button_press, max:")
    )
    proc = run_in(project, PY, "-m", "stages.scene_check", "task=push_button", "profile=smoke")
    _one_line_error(proc, "tasks/push_button.yaml", "unknown predicate 'jiont'")


def test_missing_input_artifact(project):
    proc = run_in(project, PY, "-m", "stages.render_dataset", "profile=smoke")
    _one_line_error(proc, "artifacts/box_lift/scene_check/episodes", "missing input artifact")
    _no_outputs(project)


def test_missing_params_file(project):
    proc = run_in(project, PY, "-m", "stages.scene_check", "--params", "nope.yaml")
    _one_line_error(proc, "nope.yaml")


def test_standalone_run_then_truncated_episode(project):
    run_in(project, PY, "-m", "stages.scene_check", "task=push_button", "profile=smoke", check=True)
    out = project / "artifacts" / "push_button" / "scene_check"
    episodes = sorted((out / "episodes").glob("*.mcap"))
    assert len(episodes) == 1 and (out / "metrics.json").exists()
    data = episodes[0].read_bytes()
    episodes[0].write_bytes(data[: len(data) // 2])
    proc = run_in(project, PY, "-m", "stages.render_dataset", "task=push_button", "profile=smoke")
    _one_line_error(proc, episodes[0].name, "truncated")
    rendered = project / "artifacts" / "push_button" / "render_dataset"
    leftovers = [p for p in rendered.rglob("*") if p.is_file()] if rendered.exists() else []
    assert not leftovers, leftovers


def test_multirun_writes_deterministic_sweep_folders(project):
    run_in(
        project,
        PY,
        "-m",
        "stages.scene_check",
        "-m",
        "task=box_lift,push_button",
        "profile=smoke",
        check=True,
    )
    sweep = project / "artifacts" / "sweeps" / "scene_check"
    jobs = sorted(p.name for p in sweep.iterdir() if p.is_dir())
    assert jobs == ["profile=smoke,task=box_lift", "profile=smoke,task=push_button"]
    for job, task in zip(jobs, ["box_lift", "push_button"], strict=True):
        assert (sweep / job / task / "scene_check" / "metrics.json").exists()
    assert not (project / "artifacts" / "box_lift").exists()
