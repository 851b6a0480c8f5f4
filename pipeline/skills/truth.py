"""Ground truth for measuring annotation on simulated episodes: MuJoCo's own contacts.

Annotation finds contact from geometric distances (so kinematic imports work too). On a
simulated episode the truth is what MuJoCo's collision detection reports: each recorded state
(qpos, qvel) is put back into the model and ``mj_forward`` lists the contacts the simulator
had at that instant. This module gives, in state frames, the intervals where each hand touches
each object and each object touches each fixture, and where each object moves. Annotation
never reads it; ``annotation_errors`` measures annotation against it.
"""

from __future__ import annotations

import itertools

import mujoco
import numpy as np

from pipeline.artifacts.episode import Episode
from pipeline.sim.layout import PlanarPose, apply_entity_pose
from pipeline.sim.recorder import QPOS, QVEL
from pipeline.skills.annotate import intervals
from pipeline.skills.timeline import hand_geoms, subtree_geoms
from pipeline.spatial import mj_id


def true_events(episode: Episode, scene, speed_threshold: float) -> dict:
    """``{"contacts": {"palm|object" or "object|fixture": [[first, last], ...]},
    "motion": {object: [[first, last], ...]}}`` in state frames."""
    m, task = scene.model, scene.task
    qpos, qvel = episode.streams[QPOS].data, episode.streams[QVEL].data
    data = mujoco.MjData(m)
    home = (m.body_pos.copy(), m.body_quat.copy())

    def geoms(name: str) -> set[int]:
        return set(subtree_geoms(m, mj_id(m, "body", name)))

    ees = sorted({e for s in task.skills for e in s.end_effectors})
    # Skill references may be fixture parts (a button): they count as objects here.
    objects = sorted({o.name for o in task.objects} | {s.object for s in task.skills})
    pairs: dict[str, tuple[set[int], set[int]]] = {}
    for e in ees:
        for o in objects:
            pairs[f"{e}|{o}"] = (set(hand_geoms(m, e)), geoms(o))
    for o in objects:
        for f in task.fixtures:
            if f.name != o:
                pairs[f"{o}|{f.name}"] = (geoms(o), geoms(f.name))
    bodies = {o: mj_id(m, "body", o) for o in objects}
    flags = {k: np.zeros(len(qpos), bool) for k in pairs}
    moving = {o: np.zeros(len(qpos), bool) for o in objects}
    vel = np.zeros(6)
    try:
        for name, pose in episode.meta.extra.get("layout", {}).items():
            apply_entity_pose(scene, data.qpos, name, PlanarPose(np.asarray(pose["pos"]), float(pose["yaw"])))
        for k in range(len(qpos)):
            data.qpos[:], data.qvel[:] = qpos[k], qvel[k]
            mujoco.mj_forward(m, data)
            touching = {(int(c.geom1), int(c.geom2)) for c in data.contact[: data.ncon]}
            touching |= {(b, a) for a, b in touching}
            for key, (ga, gb) in pairs.items():
                flags[key][k] = any((a, b) in touching for a in ga for b in gb)
            for o, body in bodies.items():
                mujoco.mj_objectVelocity(m, data, mujoco.mjtObj.mjOBJ_BODY, body, vel, 0)
                moving[o][k] = np.linalg.norm(vel[3:]) > speed_threshold
    finally:
        m.body_pos[:], m.body_quat[:] = home
    return {
        "contacts": {k: intervals(f) for k, f in flags.items()},
        "motion": {o: intervals(f) for o, f in moving.items()},
    }


def _joint(flags: list[list[list[int]]], n: int, min_gap: int) -> np.ndarray:
    """Frames where every interval list is on, gaps up to ``min_gap`` frames closed."""
    on = np.ones(n, bool)
    for ivs in flags:
        mask = np.zeros(n, bool)
        for a, b in ivs:
            mask[a : b + 1] = True
        on &= mask
    idx = np.flatnonzero(on)
    for a, b in itertools.pairwise(idx):
        if 1 < b - a <= min_gap + 1:
            on[a:b] = True
    return on


def _run_from(mask: np.ndarray, start: int) -> tuple[int, int] | None:
    hits = np.flatnonzero(mask[start:])
    if not len(hits):
        return None
    a = start + int(hits[0])
    off = np.flatnonzero(~mask[a:])
    return a, (a + int(off[0]) - 1 if len(off) else len(mask) - 1)


def expected_boundaries(
    doc: dict, truth: dict, phases: list[dict], n: int, settle_frames: int = 0, min_gap: int = 3
) -> dict[str, dict]:
    """The true (approach_start, contact_onset, release) of each skill in ``doc``'s order.

    Contact from MuJoCo's contacts (every end-effector of the skill touching its object);
    approach from the script: the first step after the last walk before the contact. A skill
    whose object the hands never touch continues the previous skill's hold: the script's walks
    while holding separate the two (without one, the held object's motion onset does), and the
    held object touching the reference is the onset.
    """
    out: dict[str, dict] = {}
    prev: dict[str, dict] = {}  # end-effector -> the last skill's truth
    contacts, motion = truth["contacts"], truth["motion"]
    for s in doc["skills"]:
        ees, obj = s["end_effectors"], s["object"]
        free = max((prev[e]["release"] + 1 for e in ees if e in prev), default=0)
        keys = [f"{e}|{obj}" for e in ees]
        run = (
            _run_from(_joint([contacts[k] for k in keys], n, min_gap), free)
            if all(k in contacts for k in keys)
            else None
        )
        held = next((prev[e] for e in ees if e in prev), None)
        if run is None and held is not None:  # a transfer of the held object
            release = held["release"]
            walks = [
                p for p in phases if p["kind"] == "walk_to" and held["contact_onset"] < p["start_frame"] <= release
            ]
            touch = contacts.get(f"{held['object']}|{obj}")
            if walks:  # carried by walking: the script's walk separates the skills
                held["release"] = walks[0]["start_frame"] - 1
                # the place starts with the first hand motion after the walk; with none
                # before the release (a push), where the walk stopped (its settling excluded)
                end = walks[-1]["end_frame"]
                # (before the hands let go: a reach after the grasp is released is the retreat)
                let_go = min((p["start_frame"] for p in phases if p["kind"] == "grasp" and p["start_frame"] > end),
                             default=release + 1)  # fmt: skip
                motion_steps = [
                    p
                    for p in phases
                    if p["kind"] in ("reach", "move") and end < p["start_frame"] <= min(release, let_go)
                ]
                start = motion_steps[0]["start_frame"] if motion_steps else end + 1 - settle_frames
            else:
                moves = [a for a, _ in motion.get(held["object"], []) if a > held["contact_onset"]]
                held["release"] = (moves[0] if moves else release + 1) - 1
                start = held["release"] + 1
            onset = start
            if touch is not None:
                r = _run_from(_joint([touch], n, 0), held["release"] + 1)
                onset = r[0] if r else start
            t = {"object": held["object"], "approach_start": min(start, onset), "contact_onset": onset,
                 "release": release}  # fmt: skip
        else:
            if run is None:
                raise ValueError(f"skill '{s['name']}': no MuJoCo contact of {'+'.join(ees)} with '{obj}'")
            onset, release = run
            walks = [p for p in phases if p["kind"] == "walk_to" and p["start_frame"] <= onset]
            after = walks[-1]["end_frame"] + 1 if walks else 0
            steps = [p for p in phases if p["kind"] != "walk_to" and p["start_frame"] >= max(after, free)]
            approach = min(steps[0]["start_frame"], onset) if steps else free
            t = {"object": obj, "approach_start": approach, "contact_onset": onset, "release": release}
        out[s["name"]] = t
        for e in ees:
            prev[e] = t
    return out


def annotation_errors(
    doc: dict, truth: dict, phases: list[dict], n: int, settle_frames: int = 0
) -> dict[str, dict[str, int]]:
    """Annotated minus true frame of each boundary, per skill. ``settle_frames``: how long the
    controller stands after a walk before it reports it done."""
    expected = expected_boundaries(doc, truth, phases, n, settle_frames)
    keys = ("approach_start", "contact_onset", "release")
    return {s["name"]: {k: int(s[k]) - int(expected[s["name"]][k]) for k in keys} for s in doc["skills"]}
