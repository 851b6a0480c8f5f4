"""export_groot: the task's LeRobot v3 dataset (``export_groot.source_stage``, generate_demos by
default) in Isaac-GR00T's LeRobot v2.1 layout with ``meta/modality.json`` (docs/policy.md).

    python -m stages.export_groot task=box_lift
"""

from __future__ import annotations

from pipeline.artifacts.atomic import write_json_atomic
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.schema import RootConfig
from pipeline.dataset.groot_export import export_groot
from pipeline.errors import HoiforgeError
from stages.runner import run_stage


def run(cfg: RootConfig, paths: ArtifactPaths) -> None:
    ec, out = cfg.export_groot, paths.export_groot
    source = getattr(paths, ec.source_stage, None)
    if not hasattr(source, "dataset"):
        raise HoiforgeError(f"export_groot.source_stage: '{ec.source_stage}' writes no LeRobot dataset")
    summary = export_groot(source.dataset, out.dataset, ec.vcodec)
    write_json_atomic(out.stats, {"task": cfg.task.name, **summary})
    print(f"export_groot {cfg.task.name}: {summary['episodes']} episodes, {summary['frames']} frames -> {out.dataset}")


if __name__ == "__main__":
    run_stage("export_groot", run)
