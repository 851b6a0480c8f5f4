"""evaluate: closed-loop rollouts of one policy in MuJoCo physics on the selected task (the
HumanoidMimicGen protocol, pipeline/evaluate); writes artifacts/<task>/evaluate/<policy>/
(eval_info.json with lerobot-eval's keys, metrics.json, an MCAP per rollout, MP4s of the first).

    python -m stages.evaluate task=box_lift profile=smoke                  # the replay check
    python -m stages.evaluate evaluate.policy=act evaluate.num_workers=2
    python -m stages.evaluate evaluate.policy=flow evaluate.checkpoint=PATH/pretrained_model
"""

from __future__ import annotations

from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.schema import RootConfig
from pipeline.evaluate.run import evaluate
from stages.runner import run_stage


def run(cfg: RootConfig, paths: ArtifactPaths) -> None:
    evaluate(cfg, paths)


if __name__ == "__main__":
    run_stage("evaluate", run)
