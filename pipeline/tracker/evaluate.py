"""Closed-loop tracking of whole clips: each clip from its first frame, the deterministic
policy, termination always on (the configured thresholds). Per set: success (no early
termination until the clip's end or ``eval.max_s``, the object within its threshold at the
end), MPKPE of the tracked bodies, the object's position error and contact F1 (hands and feet,
tracked vs reference labels). Tracked episodes are MCAP with the reference as a second set of
frames (``reference/<body>`` in ``/tf``, ``/reference/qpos``), so Foxglove shows both."""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np
import torch

from pipeline.artifacts.episode import Episode, EpisodeMeta, Stream, TransformStream
from pipeline.artifacts.mcap_episode import write_episode
from pipeline.sim.recorder import qpos_names, transforms_from_qpos
from pipeline.tracker.config import TrainTrackerConfig
from pipeline.tracker.env import TrackerEnv
from pipeline.tracker.library import Library
from pipeline.tracker.observations import observe
from pipeline.tracker.ppo import ActorCritic
from pipeline.tracker.references import Clip
from pipeline.tracker.termination import any_termination, terminations


def evaluate_set(ac: ActorCritic, lib: Library, clips: list[Clip], cfg: TrainTrackerConfig,
                 out_dir: Path | None = None, set_name: str = "", write: int = 0) -> dict:  # fmt: skip
    """Metrics of tracking ``clips``; the first ``write`` tracked episodes into ``out_dir``."""
    limit = cfg.eval.train_clips if set_name == "train" else cfg.eval.clips
    if limit:
        clips = clips[:limit]
    if not clips:
        return {"clips": 0}
    rows, wall0, steps = [], time.perf_counter(), 0
    tcfg = dataclasses.replace(cfg.termination, enabled=True)
    for start in range(0, len(clips), cfg.num_envs):
        chunk = clips[start : start + cfg.num_envs]
        env = TrackerEnv(lib.scene, lib.kin, chunk, cfg, len(chunk), 1.0 / lib.dt)
        for i in range(len(chunk)):
            env.place(i, i, 0)
        horizon = [min(len(c) - 1, round(cfg.eval.max_s / env.dt)) for c in chunk]
        alive = np.ones(len(chunk), dtype=bool)
        failed = np.zeros(len(chunk), dtype=bool)
        err_body = [[] for _ in chunk]
        err_obj = [[] for _ in chunk]
        pairs = [[] for _ in chunk]
        qpos = [[env.datas[i].qpos.copy()] for i in range(len(chunk))]
        obj_end = np.zeros(len(chunk))
        for _ in range(max(horizon)):
            obs = observe(env, env.read(), cfg, lib.bps)
            with torch.no_grad():
                act = ac.act_mean(torch.from_numpy(obs)).numpy().astype(np.float64)
            live = np.flatnonzero(alive)
            env.step_physics(act)  # finished envs keep stepping; their results are ignored
            steps += len(live)
            s, ref = env.read(), env.reference(0)
            reasons = terminations(env, s, ref, tcfg, cfg.contact_guidance)
            fail = any_termination(reasons)
            for i in live:
                err_body[i].append(np.mean(np.linalg.norm(s.body_pos[i] - ref["body_pos"][i], axis=-1)))
                e = float(np.linalg.norm(s.obj_pos[i] - ref["obj_pos"][i]))
                err_obj[i].append(e)
                pairs[i].append((s.contacts[i] > 0.5, ref["contacts"][i] > 0.5))
                qpos[i].append(env.datas[i].qpos.copy())
                obj_end[i] = e
                if fail[i]:
                    failed[i], alive[i] = True, False
                elif env.steps[i] >= horizon[i]:
                    alive[i] = False
            if not alive.any():
                break
        for i, clip in enumerate(chunk):
            tp = fp = fn = 0
            for got, want in pairs[i]:
                tp += int(np.sum(got & want))
                fp += int(np.sum(got & ~want))
                fn += int(np.sum(~got & want))
            success = (not failed[i]) and obj_end[i] <= tcfg.object_pos_m
            rows.append({"clip": clip.name, "success": bool(success), "frames": len(err_body[i]),
                         "mpkpe_mm": 1000 * float(np.mean(err_body[i])) if err_body[i] else None,
                         "object_pos_err_cm": 100 * float(np.mean(err_obj[i])) if err_obj[i] else None,
                         "tp": tp, "fp": fp, "fn": fn})  # fmt: skip
            if out_dir is not None and start + i < write:
                _write(out_dir / f"{set_name}_{start + i:06d}.mcap", lib, env, i, clip, np.array(qpos[i]), rows[-1])
    tp, fp, fn = (sum(r[k] for r in rows) for k in ("tp", "fp", "fn"))
    wall = time.perf_counter() - wall0
    return {
        "clips": len(rows),
        "success_rate": float(np.mean([r["success"] for r in rows])),
        "mpkpe_mm": float(np.mean([r["mpkpe_mm"] for r in rows if r["mpkpe_mm"] is not None])),
        "object_pos_err_cm": float(
            np.mean([r["object_pos_err_cm"] for r in rows if r["object_pos_err_cm"] is not None])
        ),
        "contact_f1": float(2 * tp / max(2 * tp + fp + fn, 1)),
        "tracked_s": steps * lib.dt,
        "wall_s": wall,
        "real_time_factor": steps * lib.dt / max(wall, 1e-9),  # summed over envs
        "per_clip": rows,
    }


def _write(path: Path, lib: Library, env: TrackerEnv, i: int, clip: Clip, qpos: np.ndarray, row: dict) -> None:
    m = env.models[i]
    t = np.arange(len(qpos)) * lib.dt
    ref_q = clip.qpos[: len(qpos)]
    tf = transforms_from_qpos(m, t, qpos)
    rtf = transforms_from_qpos(m, t, ref_q)
    both = TransformStream(
        t,
        [*tf.names, *(f"reference/{n}" for n in rtf.names)],
        np.concatenate([tf.pos, rtf.pos], axis=1),
        np.concatenate([tf.quat_wxyz, rtf.quat_wxyz], axis=1),
    )
    names = qpos_names(m)
    extra = {
        "stage": "train_tracker",
        "reference": clip.name,
        "layout": {k: {"pos": p.tolist(), "yaw": y} for k, (p, y) in clip.layout.items()},
        **{k: row[k] for k in ("success", "frames", "mpkpe_mm", "object_pos_err_cm")},
    }
    rates = {"physics_hz": lib.scene.sim_cfg.physics_hz, "state_hz": 1.0 / lib.dt}
    meta = EpisodeMeta(task=lib.scene.task.name, seed=0, model_hash=lib.scene.model_hash, rates=rates, extra=extra)
    streams = {"/state/qpos": Stream(t, qpos, names), "/reference/qpos": Stream(t, ref_q, names)}
    episode = Episode(meta=meta, mjcf=lib.scene.xml, transforms=both, streams=streams)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_episode(path, episode)
