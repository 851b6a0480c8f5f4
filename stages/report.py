"""report: one Markdown file and one self-contained HTML page with PNG figures, built from the
metrics files under artifacts_root (generation, evaluation, DiT, training curves, rollouts).

    python -m stages.report
    python -m stages.report report.tasks=[box_lift,push_button]
"""

from __future__ import annotations

from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.schema import RootConfig
from pipeline.report.collect import collect
from pipeline.report.render import write_report
from stages.runner import run_stage


def run(cfg: RootConfig, paths: ArtifactPaths) -> None:
    rc = cfg.report
    data = collect(paths.root, list(rc.tasks), rc.strip_frames)
    write_report(data, rc.published, paths.report)
    n = sum(len(v) for v in data.evaluations.values())
    print(f"report: {len(data.tasks)} tasks, {n} evaluations -> {paths.report.html}")


if __name__ == "__main__":
    run_stage("report", run)
