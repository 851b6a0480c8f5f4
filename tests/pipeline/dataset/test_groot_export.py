"""The GR00T export of a LeRobot v3 dataset in the project's layout (the real 70-D state and
23-D action names, ego video): read back with pyarrow and PyAV, checked against the GR00T
LeRobot schema (Isaac-GR00T's getting_started/LeRobot_compatible_data_schema.md)."""

from __future__ import annotations

import itertools
import json
import subprocess
import sys

import av
import numpy as np
import pyarrow.parquet as pq
import pytest

from pipeline.artifacts.errors import ArtifactError
from pipeline.artifacts.lerobot_io import LeRobotWriter, features_for
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.dataset.groot_export import export_groot, modality_parts, part_of
from pipeline.paths import PROJECT_ROOT
from pipeline.robot.action import ACTION_NAMES
from pipeline.robot.observation import state_names

LENGTHS, SIZE = (23, 31, 17), 32
PROMPTS = ["Lift the box from the table.", "Lift up the box."]


@pytest.fixture(scope="module")
def source(tmp_path_factory, scenes):
    """A v3 dataset with the project's features: 3 episodes, values that tag the frame."""
    _, scene = scenes("box_lift")
    feats = features_for(state_names(scene.robot.joint_names), ACTION_NAMES, {"ego": (SIZE, SIZE)})
    root = tmp_path_factory.mktemp("groot") / "artifacts"
    paths = ArtifactPaths(root, "box_lift")
    with LeRobotWriter(paths.generate_demos.dataset, "local/groot_test", 25, feats) as w:
        for e, n in enumerate(LENGTHS):
            t = np.arange(n, dtype=np.float32)
            state = np.repeat((t + 1000 * e)[:, None], 70, axis=1)
            action = np.repeat((t + 1000 * e)[:, None], 23, axis=1) + np.arange(23, dtype=np.float32)
            images = np.zeros((n, SIZE, SIZE, 3), np.uint8)
            images[..., 0] = 60 + 60 * e  # each episode its own red level
            w.add_episode({"observation.state": state, "action": action, "observation.images.ego": images},
                          task=PROMPTS[e % 2])  # fmt: skip
    return paths


@pytest.fixture(scope="module")
def exported(source):
    summary = export_groot(source.generate_demos.dataset, source.export_groot.dataset)
    return source.export_groot.dataset, summary


def _covers(parts: dict, dim: int) -> None:
    spans = sorted((p["start"], p["end"]) for p in parts.values())
    assert spans[0][0] == 0 and spans[-1][1] == dim, spans
    assert all(a[1] == b[0] and a[0] < a[1] for a, b in itertools.pairwise(spans)), spans


def test_modality_splits_state_and_action_into_named_contiguous_parts(exported):
    root, _ = exported
    modality = json.loads((root / "meta" / "modality.json").read_text())
    _covers(modality["state"], 70)
    _covers(modality["action"], 23)
    assert set(modality["action"]) == {"waist", "left_arm", "right_arm", "base_velocity", "base_height",
                                       "left_hand", "right_hand"}  # fmt: skip
    assert {"left_leg", "right_leg", "waist", "left_arm", "right_arm", "left_leg_vel", "base_gravity",
            "base_height", "left_hand", "right_hand"} <= set(modality["state"])  # fmt: skip
    assert modality["state"]["left_leg"] == {"start": 0, "end": 6}
    assert modality["action"]["left_arm"] == {"start": 3, "end": 10}
    assert modality["action"]["base_velocity"] == {"start": 17, "end": 20}
    assert modality["video"] == {"ego_view": {"original_key": "observation.images.ego"}}
    assert modality["annotation"] == {"human.task_description": {"original_key": "task_index"}}


def test_parts_of_names():
    assert part_of("right_wrist_yaw_joint_vel") == "right_arm_vel"
    assert part_of("left_ankle_roll_joint_pos") == "left_leg"
    assert part_of("grasp_right") == "right_hand"
    with pytest.raises(ValueError, match="'mystery'"):
        part_of("mystery")
    with pytest.raises(ValueError, match="not contiguous"):
        modality_parts(["waist_yaw_joint_pos", "left_elbow_joint_pos", "waist_roll_joint_pos"])


def test_per_episode_files_match_the_source_frames(exported):
    root, summary = exported
    assert summary == {"episodes": 3, "frames": sum(LENGTHS), "cameras": ["observation.images.ego"]}
    info = json.loads((root / "meta" / "info.json").read_text())
    assert info["codebase_version"] == "v2.1" and info["total_frames"] == sum(LENGTHS)
    assert info["total_episodes"] == 3 and info["total_videos"] == 3 and info["fps"] == 25
    episodes = [json.loads(x) for x in (root / "meta" / "episodes.jsonl").read_text().splitlines()]
    assert [e["length"] for e in episodes] == list(LENGTHS)
    tasks = [json.loads(x) for x in (root / "meta" / "tasks.jsonl").read_text().splitlines()]
    assert sorted(t["task"] for t in tasks) == sorted(PROMPTS)
    index = 0
    for e, n in enumerate(LENGTHS):
        rel = info["data_path"].format(episode_chunk=0, episode_index=e)
        assert rel == f"data/chunk-000/episode_{e:06d}.parquet"
        rows = pq.read_table(root / rel).to_pydict()
        assert rows["frame_index"] == list(range(n)) and set(rows["episode_index"]) == {e}
        assert rows["index"] == list(range(index, index + n))
        index += n
        assert np.allclose(np.array(rows["observation.state"])[:, 0], np.arange(n) + 1000 * e)
        assert np.allclose(np.array(rows["action"])[:, 5], np.arange(n) + 1000 * e + 5)
        assert rows["annotation.human.task_description"] == rows["task_index"]
        assert tasks[rows["task_index"][0]]["task"] == PROMPTS[e % 2]
        video = root / info["video_path"].format(episode_chunk=0, video_key="observation.images.ego", episode_index=e)
        with av.open(str(video)) as c:
            frames = [f.to_ndarray(format="rgb24") for f in c.decode(c.streams.video[0])]
        assert len(frames) == n and frames[0].shape == (SIZE, SIZE, 3)
        assert abs(float(np.mean([f[..., 0].mean() for f in frames])) - (60 + 60 * e)) < 8


def test_no_video_is_refused_and_nothing_written(tmp_path):
    feats = features_for([f"s{i}" for i in range(3)], ["grasp_left"], {})
    with LeRobotWriter(tmp_path / "src", "local/x", 25, feats) as w:
        w.add_episode({"observation.state": np.zeros((4, 3)), "action": np.zeros((4, 1))}, task="t")
    with pytest.raises(ArtifactError, match="video"):
        export_groot(tmp_path / "src", tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_the_stage_refuses_a_source_stage_without_a_dataset(tmp_path):
    cmd = [sys.executable, "-m", "stages.export_groot", f"artifacts_root={tmp_path}",
           "export_groot.source_stage=source"]  # fmt: skip
    proc = subprocess.run(cmd, cwd=PROJECT_ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2 and "export_groot.source_stage" in proc.stderr.strip().splitlines()[-1], proc.stderr
