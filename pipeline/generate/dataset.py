"""The generated dataset: accepted trials, in dataset order, replayed (no physics) through
the cameras into MCAP episodes with frames and one LeRobot v3 dataset. Rendering can run in
worker processes (headless rendering is CPU-bound); the files are written in dataset order by
the calling process."""

from __future__ import annotations

import dataclasses
import multiprocessing as mp
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from tqdm import tqdm

from pipeline.artifacts.atomic import atomic_path
from pipeline.artifacts.episode import ImageStream
from pipeline.artifacts.lerobot_io import LeRobotWriter, features_for
from pipeline.artifacts.mcap_episode import read_episode, write_episode
from pipeline.robot.action import ACTION_NAMES
from pipeline.robot.observation import state_names
from pipeline.sim.env import SimEnv
from pipeline.sim.recorder import QPOS, transforms_from_qpos
from pipeline.sim.replay import replay_frames


@dataclass
class Rendered:
    times: np.ndarray
    state: np.ndarray
    action: np.ndarray
    images: dict[str, np.ndarray]  # camera -> [T, H, W, 3]
    render_s: float


_WORKER: dict = {}


def render_episode(env: SimEnv, src: Path, render, rate_hz: float) -> Rendered:
    episode = read_episode(src)
    t0 = time.perf_counter()
    rows = list(replay_frames(env, episode, str(src), rate_hz, render.cameras,
                              render.image_width, render.image_height))  # fmt: skip
    return Rendered(np.array([r.t for r in rows]), np.stack([r.state for r in rows]).astype(np.float32),
                    np.stack([r.action for r in rows]).astype(np.float32),
                    {c: np.stack([r.images[c] for r in rows]) for c in render.cameras},
                    time.perf_counter() - t0)  # fmt: skip


def _init_worker(make_env, render, rate_hz: float) -> None:
    _WORKER.update(env=make_env(), render=render, rate_hz=rate_hz)


def _worker_render(src: Path) -> Rendered:
    return render_episode(_WORKER["env"], src, _WORKER["render"], _WORKER["rate_hz"])


def write_dataset(
    make_env: Callable[[], SimEnv],
    sources: list[Path],
    episodes_dir: Path,
    episode_path,
    dataset: Path,
    repo_id: str,
    render,
    rate_hz: float,
    prompts: list[str],
    workers: int = 1,
) -> dict:
    """Render every source episode (in ``workers`` processes), write it with frames and add
    it to the LeRobot dataset, in the order of ``sources``. ``make_env`` builds the scene's
    environment (picklable for workers). Returns rendering statistics."""
    env = make_env()
    shape = (render.image_height, render.image_width)
    features = features_for(state_names(env.scene.robot.joint_names), ACTION_NAMES,
                            dict.fromkeys(render.cameras, shape), video=render.use_videos)  # fmt: skip
    frames_total, render_s = 0, 0.0
    with (
        atomic_path(episodes_dir) as tmp_dir,
        LeRobotWriter(dataset, repo_id, int(rate_hz), features, use_videos=render.use_videos) as writer,
        _renderings(env, make_env, sources, render, rate_hz, workers) as rendered,
    ):
        tmp_dir.mkdir(parents=True)
        bar = tqdm(zip(sources, rendered, strict=False), total=len(sources), desc="render demos", unit="ep")
        for k, (src, r) in enumerate(bar):
            render_s += r.render_s
            episode = read_episode(src)
            if episode.transforms is None:  # trials record states only (pipeline/generate/trial.py)
                qpos = episode.streams[QPOS]
                episode.transforms = transforms_from_qpos(env.model, qpos.t, qpos.data)
            for cam in render.cameras:
                fovy = float(env.model.cam_fovy[env.model.camera(cam).id])
                episode.images[cam] = ImageStream(r.times, r.images[cam], cam, fovy)
            episode.meta.extra["dataset_index"] = k
            episode.meta.config["render"] = dataclasses.asdict(render)  # what made its frames
            write_episode(tmp_dir / Path(episode_path(k)).name, episode, image_format="jpeg")
            writer.add_episode({
                "observation.state": r.state,
                "action": r.action,
                **{f"observation.images.{c}": r.images[c] for c in render.cameras},
            }, task=prompts[episode.meta.seed % len(prompts)])  # fmt: skip
            frames_total += len(r.times)
    per_s = frames_total * len(render.cameras) / render_s * min(workers, len(sources)) if render_s else None
    return {"frames": frames_total, "render_s": render_s, "render_workers": workers, "rendered_frames_per_s": per_s}


class _renderings:
    """The rendered episodes in order: in this process, or from a pool of ``workers``."""

    def __init__(self, env, make_env, sources, render, rate_hz, workers):
        self.args = (env, make_env, sources, render, rate_hz, workers)
        self.pool = None

    def __enter__(self):
        env, make_env, sources, render, rate_hz, workers = self.args
        if workers <= 1 or len(sources) <= 1:
            return (render_episode(env, src, render, rate_hz) for src in sources)
        self.pool = mp.get_context("spawn").Pool(workers, _init_worker, (make_env, render, rate_hz))
        return self.pool.imap(_worker_render, sources, chunksize=1)

    def __exit__(self, *exc) -> bool:
        if self.pool is not None:
            self.pool.terminate()
        return False
