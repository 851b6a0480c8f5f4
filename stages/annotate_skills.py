"""annotate_skills: segment the source demo into the task's skills automatically (contacts
from the recorded state, distances for kinematic imports), build and check the precedence
DAG, apply manual overrides, and write skills.json plus the episode with a /skills channel.

    python -m stages.annotate_skills task=push_button
"""

from __future__ import annotations

from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.schema import RootConfig
from pipeline.skills.annotate import annotate_source
from stages.runner import run_stage


def run(cfg: RootConfig, paths: ArtifactPaths) -> None:
    doc = annotate_source(cfg, paths)
    names = ", ".join(f"{s['name']} [{s['approach_start']}-{s['release']}]" for s in doc["skills"])
    print(f"annotate_skills {cfg.task.name}: {names}")


if __name__ == "__main__":
    run_stage("annotate_skills", run)
