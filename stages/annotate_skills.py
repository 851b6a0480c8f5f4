"""annotate_skills: segment the source demo into the task's skills automatically (contacts
from the recorded state, distances for kinematic imports), build and check the precedence
DAG, apply manual overrides, and write skills.json plus the episode with a /skills channel.

    python -m stages.annotate_skills task=push_button
"""

from __future__ import annotations

from pipeline.artifacts.episode import Event
from pipeline.artifacts.errors import require_file
from pipeline.artifacts.mcap_episode import read_episode, write_episode
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.artifacts.skills_file import write_skills
from pipeline.config.schema import RootConfig
from pipeline.sim.scene import build_scene
from pipeline.skills.annotate import annotate
from pipeline.skills.segment import SegmentParams
from stages.runner import run_stage

BOUNDARIES = ("approach_start", "contact_onset", "release")


def run(cfg: RootConfig, paths: ArtifactPaths) -> None:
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
    names = ", ".join(f"{s['name']} [{s['approach_start']}-{s['release']}]" for s in doc["skills"])
    print(f"annotate_skills {cfg.task.name}: {names}")


if __name__ == "__main__":
    run_stage("annotate_skills", run)
