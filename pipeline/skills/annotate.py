"""Annotating a source demo: timeline -> segments -> DAG -> the skills document."""

from __future__ import annotations

from dataclasses import asdict

import numpy as np

from pipeline.artifacts.episode import Episode, Event
from pipeline.artifacts.errors import require_file
from pipeline.artifacts.mcap_episode import read_episode, write_episode
from pipeline.artifacts.skills_file import write_skills
from pipeline.sim.scene import build_scene
from pipeline.skills.object_frames import poses_in_object, stance_in_object
from pipeline.skills.segment import SegmentParams, apply_overrides, segment_skills
from pipeline.skills.timeline import Timeline, build_timeline
from pipeline.task.dag import build_dag


def intervals(mask: np.ndarray) -> list[list[int]]:
    """[[first, last], ...] frame intervals where ``mask`` is true."""
    out, start = [], None
    for i, m in enumerate(mask):
        if m and start is None:
            start = i
        if not m and start is not None:
            out.append([start, i - 1])
            start = None
    if start is not None:
        out.append([start, len(mask) - 1])
    return out


def annotate(episode: Episode, scene, params: SegmentParams, overrides: dict, source: str, object_speed: float) -> dict:
    """The skills document (see ``pipeline.artifacts.skills_file``) for ``episode``."""
    task = scene.task
    where = f"tasks/{task.name}.yaml"
    dag = build_dag(task.skills, where)
    ees = sorted({e for s in task.skills for e in s.end_effectors})
    objects = sorted({s.object for s in task.skills} | {o.name for o in task.objects})
    fixtures = [f.name for f in task.fixtures]
    tl: Timeline = build_timeline(episode, scene, ees, objects, fixtures, source)
    segments = segment_skills(tl, task.skills, dag, params, f"{source}")
    if overrides:
        apply_overrides(segments, overrides, f"{source} (overrides)")
    dt = float(np.median(np.diff(tl.t)))
    skills = []
    for seg in segments:
        doc = asdict(seg)
        doc["frame_range"] = [seg.approach_start, seg.end]
        doc.pop("end")
        doc["stance_in_object"] = stance_in_object(tl, seg.object, seg.approach_start)
        doc["ee_poses_in_object"] = {
            e: poses_in_object(tl, e, seg.object, seg.approach_start, seg.end).tolist() for e in seg.end_effectors
        }
        doc["ee_poses_in_start_frame"] = {
            e: poses_in_object(tl, e, seg.object, seg.approach_start, seg.end, frozen=True).tolist()
            for e in seg.end_effectors
        }
        if tl.ee_cmd_pos is not None:
            doc["ee_targets_in_start_frame"] = {
                e: poses_in_object(tl, e, seg.object, seg.approach_start, seg.end, frozen=True,
                                   commanded=True).tolist()
                for e in seg.end_effectors
            }  # fmt: skip
        skills.append(doc)
    motion = {}
    for o in objects:
        speed = np.linalg.norm(np.diff(tl.obj_pos[o], axis=0, prepend=tl.obj_pos[o][:1]), axis=1) / dt
        motion[o] = intervals(speed > object_speed)
    fixture_contact = {f"{o}|{f}": intervals(d <= params.contact_dist) for (o, f), d in tl.fixture_dist.items()}
    return {
        "task": task.name,
        "episode": source,
        "kinematic": episode.meta.kinematic,
        "rate_hz": 1.0 / dt,
        "frames": len(tl.t),
        "skills": skills,
        "dag": {"nodes": dag.nodes, "edges": [list(e) for e in dag.edges], "groups": dag.groups,
                "order": dag.order},
        "object_motion": motion,
        "object_fixture_contact": fixture_contact,
    }  # fmt: skip


BOUNDARIES = ("approach_start", "contact_onset", "release")


def annotate_source(cfg, paths) -> dict:
    """The ``annotate_skills`` stage's work: annotate ``paths.source.episode`` under
    ``cfg.annotate_skills`` and write the skills document and the episode with a ``/skills``
    channel (one event per skill boundary) to ``paths.annotate_skills``; returns the document."""
    ac = cfg.annotate_skills
    src = require_file(paths.source.episode, "source demo (run source_demo)")
    episode = read_episode(src)
    scene = build_scene(cfg.robot, cfg.task, cfg.sim)
    params = SegmentParams(
        contact_dist=ac.contact_dist_kinematic if episode.meta.kinematic else ac.contact_dist,
        rest_speed=ac.rest_speed, min_rest=ac.min_rest, min_gap=ac.min_gap, walk_speed=ac.walk_speed,
        object_speed=ac.object_speed,
    )  # fmt: skip
    doc = annotate(episode, scene, params, dict(ac.overrides), str(src), ac.object_speed)
    doc["episode"] = src.relative_to(paths.root).as_posix()  # not where this checkout is: it is hashed
    t = episode.streams["/state/qpos"].t
    for skill in doc["skills"]:
        for key in BOUNDARIES:
            frame = skill[key]
            episode.events.append(Event("/skills", float(t[frame]), {
                "skill": skill["name"], "event": key, "frame": frame,
                "end_effectors": skill["end_effectors"], "object": skill["object"],
                "automatic": skill["automatic"][key],
            }))  # fmt: skip
    episode.events.sort(key=lambda e: e.t)
    out = paths.annotate_skills
    write_episode(out.episode, episode)
    write_skills(out.skills, doc)
    return doc
