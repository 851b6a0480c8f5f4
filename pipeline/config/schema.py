"""Typed schema of the composed config tree (``conf/``), one dataclass per top-level key.

Values live in YAML only: every field is ``MISSING`` here, so a key absent from ``conf/`` is
an error, not a silent code default.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from omegaconf import MISSING

from pipeline.control.config import ControlConfig, SceneCheckConfig
from pipeline.dataset.config import ExportGrootConfig, RenderConfig
from pipeline.evaluate.config import EvaluateConfig
from pipeline.generate.config import GenerateConfig
from pipeline.hoi.config import TrainDitConfig
from pipeline.policy.config import TrainPolicyConfig
from pipeline.report.config import ReportConfig
from pipeline.robot.config import RobotConfig
from pipeline.sim.config import SimConfig
from pipeline.skills.config import AnnotateSkillsConfig
from pipeline.sources.config import SourceDemoConfig
from pipeline.task.schema import TaskConfig
from pipeline.tracker.config import TrainTrackerConfig


@dataclass
class RootConfig:
    """The whole composed config (what ``params.yaml`` holds)."""

    profile_name: str = MISSING
    seed: int = MISSING
    artifacts_root: str = MISSING
    task: TaskConfig = field(default_factory=TaskConfig)
    # conf/config.yaml: the task tree's digest (pipeline/config/digest.py), what DVC stages declare
    task_digest: str = MISSING
    robot: RobotConfig = field(default_factory=RobotConfig)
    sim: SimConfig = field(default_factory=SimConfig)
    control: ControlConfig = field(default_factory=ControlConfig)
    scene_check: SceneCheckConfig = field(default_factory=SceneCheckConfig)
    render_dataset: RenderConfig = field(default_factory=RenderConfig)  # replay into a LeRobot dataset
    source_demo: SourceDemoConfig = field(default_factory=SourceDemoConfig)
    annotate_skills: AnnotateSkillsConfig = field(default_factory=AnnotateSkillsConfig)
    generate_demos: GenerateConfig = field(default_factory=GenerateConfig)
    export_groot: ExportGrootConfig = field(default_factory=ExportGrootConfig)
    train_dit: TrainDitConfig = field(default_factory=TrainDitConfig)
    train_policy: TrainPolicyConfig = field(default_factory=TrainPolicyConfig)
    train_tracker: TrainTrackerConfig = field(default_factory=TrainTrackerConfig)
    evaluate: EvaluateConfig = field(default_factory=EvaluateConfig)
    report: ReportConfig = field(default_factory=ReportConfig)
