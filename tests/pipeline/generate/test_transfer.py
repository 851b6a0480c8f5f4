"""Transfer walks (a push, a carry) follow the source: its speed caps and turn, and the objects
riding on the held one go along in the path check."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.artifacts.episode import Stream
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.generate.adapt import SkillPlan
from pipeline.generate.runner import build_runner
from pipeline.generate.source import SOURCE_SPEED_FLOOR, SourceReplay
from tests.conftest import load_config

DEFAULT_CAPS = [0.3, 0.15, 0.5]


def _plan(name: str, frames: tuple[int, int]) -> SkillPlan:
    return SkillPlan(name, "box", ["left_palm"], np.zeros(3), {"left_palm": np.zeros((1, 7))}, frames)


def _speed(plans: dict, action: np.ndarray, name: str):
    t = np.arange(len(action)) / 25.0  # the action stream's rate, state frames at 50 Hz
    # No env: the walk's caps and turn read only the action stream.
    source = SourceReplay(None, Stream(t, action, [str(i) for i in range(23)]), None, 50.0, DEFAULT_CAPS)
    all_plans = list(plans.values())
    return source.walk_speed(plans[name], all_plans), source.turn(plans[name], all_plans)


def test_transfer_walk_caps_are_the_source_walks():
    """Walking while holding (state frames 100-200) gives that walk's largest commands as caps,
    with a floor, and its turn; a walk holding nothing keeps the facade's caps (None)."""
    plans = {"pick": _plan("pick", (20, 100)), "place": _plan("place", (200, 260))}
    action = np.zeros((140, 23))
    action[:10, 17:20] = [0.3, 0.0, 0.0]  # the approach walk, hands empty
    action[50:100, 17:20] = [0.2, -0.05, 0.01]  # the carry, state frames 100-200
    action[50:100, 21:23] = 1.0
    assert _speed(plans, action, "pick") == (None, 0.0)
    caps, turn = _speed(plans, action, "place")
    assert caps == pytest.approx([0.2, 0.05, SOURCE_SPEED_FLOOR * DEFAULT_CAPS[2]])
    assert turn == pytest.approx(50 * 0.01 / 25.0), "the source's yaw-rate commands, integrated"
    action[50:100, 21:23] = 0.0  # the same walk, nothing held: not a transfer
    assert _speed(plans, action, "place")[0] is None
    action[50:100, 17:20] = 0.0  # standing still holding it: no walk to copy
    action[50:100, 21:23] = 1.0
    assert _speed(plans, action, "place")[0] is None


TASK = "push_shelf_forward"


@pytest.fixture(scope="module")
def push_runner(annotated_root, tmp_path_factory):
    cfg = load_config(f"task={TASK}", "profile=smoke")
    paths = ArtifactPaths(annotated_root(TASK), TASK)
    runner = build_runner(cfg, str(paths.annotate_skills.skills), str(paths.annotate_skills.episode))
    return runner, tmp_path_factory.mktemp("trials")


def test_push_walk_carries_the_box_at_the_source_speed(push_runner):
    runner, out = push_runner
    assert runner.walk_speeds["reach_handle"] is None, "the approach holds nothing"
    caps = np.asarray(runner.walk_speeds["push_to_target"])
    assert caps[0] < DEFAULT_CAPS[0], "the source pushes slower than the facade walks"
    env = runner.env
    seen = {}
    plan_route = runner.route.plan

    def spy(goal, target):  # called as the push walk is planned, right after reach_handle
        seen["carried"] = runner.route.carried_objects()
        seen["walk_start"] = env.time
        return plan_route(goal, target)

    runner.route.plan = spy
    result = runner.run(0, out / "trial_000000.mcap")
    assert result.reason != "collision_planned", result.detail
    assert seen["carried"] == ["cart", "box"], "the box riding on the held cart goes along"
    from pipeline.artifacts.mcap_episode import read_episode

    action = read_episode(out / "trial_000000.mcap").streams["/action"]
    walking = action.data[action.t > seen["walk_start"], 17:20]
    assert np.any(np.abs(walking[:, 0]) > 0.5 * caps[0]), "the push walk ran"
    assert np.all(np.abs(walking) <= caps + 1e-9)
