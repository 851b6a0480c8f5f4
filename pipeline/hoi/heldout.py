"""Held-out evaluation of HOI motion: each held-out episode of a task as a case (its ground
truth, the query whose answer it is, the waypoints and the evaluation setup), scored by
:func:`pipeline.hoi.evaluate.evaluate_motion` (MPJPE, condition errors, contacts, foot sliding,
penetration: :mod:`pipeline.metrics`); ``evaluate_task`` scores a generator and both baselines
on every case. Any stage that has a motion for a held-out case scores it with ``score``."""

from __future__ import annotations

import copy
import time
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from pipeline.artifacts.atomic import atomic_path
from pipeline.artifacts.episode import EpisodeMeta
from pipeline.hoi.corpus import TaskData
from pipeline.hoi.dataset import key_sequence
from pipeline.hoi.evaluate import EvalSetup, evaluate_motion, mean_trajectory, nearest_neighbour, physical_metrics
from pipeline.hoi.generator import HoiGenerator
from pipeline.hoi.interpolation import interpolate, uniform_times
from pipeline.hoi.kinematics import Kinematics, write_kinematic_episode
from pipeline.hoi.postprocess import KeyPostprocess
from pipeline.hoi.query import HoiQuery, query_from_keys
from pipeline.hoi.representation import HoiSequence
from pipeline.hoi.retrieval import RetrievedInit, sampling_init

BASELINES = ("nearest_neighbour", "mean_trajectory")
# With retrieval-initialised sampling: what the sampler starts from, scored on its own (the
# retrieved, aligned keys interpolated as the model's are), so what the DiT adds shows.
RETRIEVED_INIT = "retrieved_init"


@dataclass
class HeldOutCase:
    """One held-out episode of a task, ready to score motions against."""

    index: int  # in the task's held-out episodes
    gt: HoiSequence  # the dense ground truth
    meta: EpisodeMeta
    kin: Kinematics  # the episode's scene (its layout), for body positions and sample episodes
    setup: EvalSetup
    keys: HoiSequence  # the ground truth's key actions
    query: HoiQuery  # the conditions taken from the ground truth
    waypoint_t: np.ndarray  # [W] times of the query's waypoints
    waypoint_xy: np.ndarray  # [W, 2]


def held_out_cases(td: TaskData, tc) -> Iterator[HeldOutCase]:
    """The held-out episodes of ``td`` as cases, under ``tc`` (``conf/train_dit``: data,
    keyactions, window, eval); the j-th takes the task's prompt j (cycling)."""
    for j, (gt, meta) in enumerate(zip(td.held_out, td.held_out_meta, strict=True)):
        kin = Kinematics(td.scene, meta.extra.get("layout"), td.bodies.object_body)
        setup = EvalSetup(kin, td.shape, tc.data.hand_contact_m, tc.eval.ankle_height_m,
                          tc.eval.toe_height_m, tc.eval.penetration_m)  # fmt: skip
        keys = key_sequence(gt, tc.keyactions, tc.window.keys)
        query = query_from_keys(keys, td.name, td.prompts[j % len(td.prompts)], tc.window.waypoint_every)
        slots = sorted(query.waypoints)
        wp_t, wp_xy = keys.t[slots], np.array([query.waypoints[g] for g in slots]).reshape(-1, 2)
        yield HeldOutCase(j, gt, meta, kin, setup, keys, query, wp_t, wp_xy)


def score(case: HeldOutCase, motion: HoiSequence) -> dict[str, float]:
    """The metrics of ``motion`` (dense) against the case's ground truth."""
    return evaluate_motion(motion, case.gt, case.waypoint_t, case.waypoint_xy, case.setup)


def mean_rows(rows: list[dict]) -> dict:
    """Per-key mean of metric rows, NaNs ignored (``{}`` for no rows)."""
    return {k: float(np.nanmean([r[k] for r in rows])) for k in rows[0]} if rows else {}


def init_motion(init: RetrievedInit, sampling, contact_mode: str) -> HoiSequence:
    """The retrieved keys alone as a dense motion (interpolated at ``sampling.output_hz``)."""
    keys = init.keys
    return interpolate(keys, keys.t[0] + uniform_times(keys.t[-1] - keys.t[0], sampling.output_hz), contact_mode)


def evaluate_task(gen: HoiGenerator, td: TaskData, train_keys: list[HoiSequence], tc, out) -> dict:
    """The generator, both baselines and the ground truth's physical metrics on the held-out
    episodes of ``td`` (``train_keys``: the task's training key sequences, what
    retrieval-initialised sampling retrieves from), as mean metrics. The first
    ``tc.eval.write_samples`` generated motions are written as kinematic episodes under
    ``out`` (the ``train_dit`` artifact paths)."""
    name = td.name
    rows: dict[str, list] = {"model": [], RETRIEVED_INIT: [], **{b: [] for b in BASELINES}, "ground_truth": []}
    wall, motion_s = 0.0, 0.0
    with atomic_path(out.samples(name)) as tmp:
        tmp.mkdir(parents=True)
        for case in held_out_cases(td, tc):
            j, query = case.index, case.query
            t0 = time.perf_counter()
            init = sampling_init(train_keys, query, tc.sampling)
            post = KeyPostprocess(case.kin, td.bodies, tc.postprocess)
            _, dense = gen.generate_dense(query, tc.sampling, tc.eval.sample_seed + j, tc.keyactions.contact_mode,
                                          init, post)  # fmt: skip
            wall += time.perf_counter() - t0
            motion_s += dense.t[-1] - dense.t[0]
            rows["model"].append(score(case, dense))
            if init is not None:
                rows[RETRIEVED_INIT].append(score(case, init_motion(init, tc.sampling, tc.keyactions.contact_mode)))
            baselines = {"nearest_neighbour": nearest_neighbour(td.train, case.gt, case.waypoint_t),
                         "mean_trajectory": mean_trajectory(td.train, case.gt)}  # fmt: skip
            for base, motion in baselines.items():
                rows[base].append(score(case, motion))
            rows["ground_truth"].append(physical_metrics(case.gt, case.setup))
            if j < tc.eval.write_samples:
                meta = copy.deepcopy(case.meta)
                meta.extra = {**meta.extra, "source": "train_dit", "prompt": query.prompt,
                              "stage": "train_dit", "conditioned_on_seed": case.meta.seed}  # fmt: skip
                write_kinematic_episode(tmp / out.sample(name, j).name, case.kin, dense, meta)
    return {
        "task": name,
        "held_out_episodes": len(td.held_out),
        "held_out_is_train": td.held_out_is_train,
        "generation_s_per_motion_s": wall / motion_s if motion_s > 0 else None,
        **{k: mean_rows(v) for k, v in rows.items() if v or k != RETRIEVED_INIT},
    }
