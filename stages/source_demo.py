"""source_demo: the task's one source demonstration, as artifacts/<task>/source/episode.mcap.

``source_demo.kind`` selects it: ``scripted`` (the task's ``demo:`` script run in physics by
the controller facade; the stage fails unless it succeeds on the nominal layout), ``npz`` (a
retargeted motion) or ``lerobot`` (a dataset episode); imports are kinematic.

    python -m stages.source_demo task=push_button
"""

from __future__ import annotations

from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.schema import RootConfig
from pipeline.sources.demo import record_source_demo
from stages.runner import run_stage


def run(cfg: RootConfig, paths: ArtifactPaths) -> None:
    summary = record_source_demo(cfg, paths)
    print(f"source_demo {cfg.task.name}: {cfg.source_demo.kind} episode, {summary['duration_s']:.1f} s "
          f"-> {paths.source.episode}")  # fmt: skip


if __name__ == "__main__":
    run_stage("source_demo", run)
