"""LeRobot v3 dataset writing and reading, offline and atomic."""

import numpy as np
import pytest

from pipeline.artifacts.errors import ArtifactError, MissingArtifactError
from pipeline.artifacts.lerobot_io import (
    LeRobotWriter,
    features_for,
    open_lerobot_dataset,
    read_lerobot_info,
)

STATE = [f"q{i}" for i in range(4)]
ACTION = ["vx", "vy", "yaw_rate"]
T, H, W = 10, 32, 32


def no_hub(*args, **kwargs):
    raise AssertionError("LeRobot tried to reach the Hugging Face Hub")


@pytest.fixture(scope="module")
def offline():
    """Makes any Hub access by LeRobot fail the test."""
    import lerobot.datasets.lerobot_dataset as lds

    with pytest.MonkeyPatch.context() as m:
        for name in ("snapshot_download", "get_safe_version", "HfApi"):
            m.setattr(lds, name, no_hub)
        yield


def episode(rng: np.random.Generator) -> dict[str, np.ndarray]:
    return {
        "observation.state": rng.standard_normal((T, len(STATE))),  # float64: cast to float32
        "action": rng.standard_normal((T, len(ACTION))).astype(np.float32),
        "observation.images.head": rng.integers(0, 256, (T, H, W, 3), dtype=np.uint8),
    }


@pytest.fixture(scope="module")
def dataset(tmp_path_factory, offline):
    root = tmp_path_factory.mktemp("lerobot") / "demos"
    rng = np.random.default_rng(0)
    episodes = [episode(rng), episode(rng)]
    feats = features_for(STATE, ACTION, {"head": (H, W)})
    with LeRobotWriter(root, "local/demos", fps=25, features=feats) as w:
        w.add_episode(episodes[0], task="lift the box")
        w.add_episode(episodes[1], task="push the button")
        assert not root.exists()  # built aside, appears on close
    return root, episodes


def test_features_for():
    f = features_for(["a", "b"], ["c"], {"head": (24, 32)}, video=False)
    assert f["observation.state"] == {"dtype": "float32", "shape": (2,), "names": ["a", "b"]}
    assert f["action"]["names"] == ["c"]
    assert f["observation.images.head"] == {
        "dtype": "image",
        "shape": (24, 32, 3),
        "names": ["height", "width", "channels"],
    }
    assert features_for([], [], {"c": (1, 2)})["observation.images.c"]["dtype"] == "video"


def test_reopen_with_plain_lerobot(dataset, offline):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    root, episodes = dataset
    ds = LeRobotDataset("local/demos", root=root)
    assert len(ds) == 2 * T
    assert ds.num_episodes == 2
    assert ds.meta.video_keys == ["observation.images.head"]
    frame = ds[T + 3]  # episode 1, frame 3
    assert frame["episode_index"].item() == 1 and frame["frame_index"].item() == 3
    assert frame["task"] == "push the button"
    assert frame["action"].numpy().dtype == np.float32
    assert np.array_equal(frame["action"].numpy(), episodes[1]["action"][3])
    state = episodes[1]["observation.state"][3].astype(np.float32)
    assert np.array_equal(frame["observation.state"].numpy(), state)
    assert tuple(frame["observation.images.head"].shape) == (3, H, W)  # decoded video, CHW
    assert not (root / "images").exists()  # LeRobot's temporary frame folders are gone


def test_open_lerobot_dataset(dataset, offline):
    root, episodes = dataset
    ds = open_lerobot_dataset(root, "local/demos")
    assert ds.features["action"]["names"] == ACTION
    assert ds.meta.robot_type == "unitree_g1"
    assert ds.fps == 25
    assert np.array_equal(ds[0]["action"].numpy(), episodes[0]["action"][0])
    assert read_lerobot_info(root)["total_episodes"] == 2


def test_failure_inside_writer_leaves_nothing(tmp_path, offline):
    root = tmp_path / "demos"
    feats = features_for(STATE, ACTION, {"head": (H, W)})
    with (
        pytest.raises(RuntimeError, match="generation failed"),
        LeRobotWriter(root, "local/demos", fps=25, features=feats) as w,
    ):
        w.add_episode(episode(np.random.default_rng(1)), task="lift the box")
        raise RuntimeError("generation failed")
    assert list(tmp_path.iterdir()) == []


def test_bad_episode_and_empty_dataset(tmp_path, offline):
    root = tmp_path / "demos"
    feats = features_for(STATE, ACTION)
    with (
        pytest.raises(ValueError, match="missing"),
        LeRobotWriter(root, "local/demos", fps=25, features=feats) as w,
    ):
        w.add_episode({"action": np.zeros((T, 3))}, task="x")
    with (
        pytest.raises(ArtifactError, match="no episodes"),
        LeRobotWriter(root, "local/demos", fps=25, features=feats),
    ):
        pass
    assert list(tmp_path.iterdir()) == []


def test_images_without_video(tmp_path, offline):
    root = tmp_path / "demos"
    feats = features_for(STATE, ACTION, {"head": (8, 8)})  # "video" features, stored as images
    rng = np.random.default_rng(2)
    frames = {
        "observation.state": rng.standard_normal((3, 4)),
        "action": rng.standard_normal((3, 3)),
        "observation.images.head": rng.integers(0, 256, (3, 8, 8, 3), dtype=np.uint8),
    }
    with LeRobotWriter(root, "local/demos", 25, feats, use_videos=False) as w:
        w.add_episode(frames, task="x")
    ds = open_lerobot_dataset(root)
    assert ds.meta.video_keys == [] and ds.meta.image_keys == ["observation.images.head"]
    img = ds[1]["observation.images.head"]  # PNG in parquet: lossless, float in [0, 1]
    assert np.array_equal(
        (img.numpy() * 255).round().astype(np.uint8).transpose(1, 2, 0),
        frames["observation.images.head"][1],
    )


def test_open_errors(tmp_path, offline):
    missing = tmp_path / "nope"
    with pytest.raises(MissingArtifactError) as info:
        open_lerobot_dataset(missing)
    assert "\n" not in str(info.value) and str(info.value).startswith(str(missing))
    assert not missing.exists()  # LeRobot would have created it

    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "README").write_text("hi")
    with pytest.raises(ArtifactError, match="not a LeRobot dataset") as info:
        open_lerobot_dataset(foreign)
    assert str(info.value).startswith(f"{foreign}: ")

    half = tmp_path / "half"
    (half / "meta").mkdir(parents=True)
    (half / "meta" / "info.json").write_text('{"codebase_version": "v3.0"}')
    with pytest.raises(ArtifactError, match="incomplete LeRobot dataset"):
        open_lerobot_dataset(half)

    (half / "meta" / "info.json").write_text('{"codebase_version": "v2.1"}')
    with pytest.raises(ArtifactError, match=r"'v2\.1', expected 'v3\.0'"):
        open_lerobot_dataset(half)


def test_missing_video_file_is_reported_not_downloaded(dataset, tmp_path, offline):
    import shutil

    root, _ = dataset
    copy = tmp_path / "copy"
    shutil.copytree(root, copy)
    for mp4 in (copy / "videos").rglob("*.mp4"):
        mp4.unlink()
    with pytest.raises(ArtifactError, match=r"incomplete LeRobot dataset \(episode 0: no videos/"):
        open_lerobot_dataset(copy)


def test_tiny_video_frames_are_refused_before_encoding(tmp_path):
    from pipeline.artifacts.errors import ArtifactError

    feats = features_for(["a"], ["b"], {"ego": (16, 16)})
    with pytest.raises(ArtifactError, match="at least 32 px"):
        LeRobotWriter(tmp_path / "ds", "hoiforge/test", 25, feats)
    assert not (tmp_path / "ds").exists()
