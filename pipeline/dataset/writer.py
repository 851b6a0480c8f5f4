"""The one dataset writer: recorded episodes, in dataset order, replayed (no physics) through
the cameras at the dataset rate into one LeRobot v3 dataset (observation.state,
observation.images.*, action, task: the task prompt the episode's seed picks) and, where
asked, into MCAP episodes with their camera frames and body transforms. Rendering can run in
worker processes (headless rendering is CPU-bound); the files are written in dataset order by
the calling process."""

from __future__ import annotations

import contextlib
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
from pipeline.dataset.config import RenderConfig
from pipeline.robot.action import ACTION_NAMES
from pipeline.robot.observation import state_names
from pipeline.sim.env import SimEnv
from pipeline.sim.recorder import QPOS, transforms_from_qpos
from pipeline.sim.replay import replay_frames
from pipeline.sim.scene import build_scene


@dataclass
class Rendered:
    seed: int  # the episode's (it picks the prompt)
    times: np.ndarray
    state: np.ndarray
    action: np.ndarray
    images: dict[str, np.ndarray]  # camera -> [T, H, W, 3]
    render_s: float


@dataclass
class EpisodeOutput:
    """Rendered episodes written as MCAP with frames: into ``folder`` (atomically, all or
    none), the k-th in dataset order named as ``path(k)``."""

    folder: Path
    path: Callable[[int], Path]


_WORKER: dict = {}


def make_env(cfg) -> SimEnv:
    """The environment of ``cfg``'s task (``functools.partial(make_env, cfg)``: the picklable
    ``make_env`` of ``write_dataset``)."""
    return SimEnv(build_scene(cfg.robot, cfg.task, cfg.sim))


def prompt_of(seed: int, prompts: list[str]) -> str:
    """The task prompt of an episode: its seed picks one (cycling)."""
    return prompts[seed % len(prompts)]


def render_episode(env: SimEnv, src: Path, render: RenderConfig, rate_hz: float) -> Rendered:
    episode = read_episode(src)
    t0 = time.perf_counter()
    rows = list(replay_frames(env, episode, str(src), rate_hz, render.cameras,
                              render.image_width, render.image_height))  # fmt: skip
    return Rendered(episode.meta.seed, np.array([r.t for r in rows]),
                    np.stack([r.state for r in rows]).astype(np.float32),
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
    dataset: Path,
    repo_id: str,
    render: RenderConfig,
    rate_hz: int,
    prompts: list[str],
    workers: int = 1,
    episodes: EpisodeOutput | None = None,
    desc: str = "render",
) -> dict:
    """Render every source episode (in ``workers`` processes) and add it to the LeRobot
    dataset ``dataset`` (and, with ``episodes``, write it with its frames), in the order of
    ``sources``. ``make_env`` builds the scene's environment (picklable for workers).
    Returns rendering statistics."""
    env = make_env()
    shape = (render.image_height, render.image_width)
    features = features_for(state_names(env.scene.robot.joint_names), ACTION_NAMES,
                            dict.fromkeys(render.cameras, shape), video=render.use_videos)  # fmt: skip
    frames_total, render_s = 0, 0.0
    with (
        atomic_path(episodes.folder) if episodes else contextlib.nullcontext() as tmp_dir,
        LeRobotWriter(dataset, repo_id, int(rate_hz), features, use_videos=render.use_videos) as writer,
        _renderings(env, make_env, sources, render, rate_hz, workers) as rendered,
    ):
        if episodes:
            tmp_dir.mkdir(parents=True)
        bar = tqdm(zip(sources, rendered, strict=False), total=len(sources), desc=desc, unit="ep")
        for k, (src, r) in enumerate(bar):
            render_s += r.render_s
            if episodes:
                _write_episode(env, src, r, render, k, tmp_dir / Path(episodes.path(k)).name)
            writer.add_episode({
                "observation.state": r.state,
                "action": r.action,
                **{f"observation.images.{c}": r.images[c] for c in render.cameras},
            }, task=prompt_of(r.seed, prompts))  # fmt: skip
            frames_total += len(r.times)
    env.close()
    per_s = frames_total * len(render.cameras) / render_s * min(workers, len(sources)) if render_s else None
    return {"frames": frames_total, "render_s": render_s, "render_workers": workers, "rendered_frames_per_s": per_s}


def _write_episode(env: SimEnv, src: Path, r: Rendered, render: RenderConfig, k: int, path: Path) -> None:
    """The source episode with the camera frames of ``r``, body transforms, its dataset index
    and the render settings."""
    episode = read_episode(src)
    if episode.transforms is None:  # trials record states only (pipeline/generate/trial.py)
        qpos = episode.streams[QPOS]
        episode.transforms = transforms_from_qpos(env.model, qpos.t, qpos.data)
    for cam in render.cameras:
        fovy = float(env.model.cam_fovy[env.model.camera(cam).id])
        episode.images[cam] = ImageStream(r.times, r.images[cam], cam, fovy)
    episode.meta.extra["dataset_index"] = k
    episode.meta.config["render"] = dataclasses.asdict(render)  # what made its frames
    write_episode(path, episode, image_format="jpeg")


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
