"""The artifact layout: every path a stage reads or writes comes from here.

``artifacts/<task>/<stage>/...`` — deterministic, never timestamped. ``dvc.yaml`` lists the
same paths; ``tests/pipeline/artifacts/test_paths.py`` checks that the two agree.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from pipeline.paths import resolve


@dataclass(frozen=True)
class SceneCheckPaths:
    root: Path

    @property
    def episodes(self) -> Path:
        return self.root / "episodes"

    def episode(self, index: int) -> Path:
        return self.episodes / f"episode_{index:06d}.mcap"

    @property
    def metrics(self) -> Path:
        return self.root / "metrics.json"

    @property
    def plots(self) -> Path:
        return self.root / "plots" / "pelvis_height.csv"


@dataclass(frozen=True)
class RenderDatasetPaths:
    root: Path

    @property
    def dataset(self) -> Path:
        return self.root / "lerobot"

    @property
    def stats(self) -> Path:
        return self.root / "stats.json"


@dataclass(frozen=True)
class TrainDitPaths:
    """The DiT lives under ``artifacts/<train_dit.group>/train_dit`` (group: the task's name, or
    a name of the task set when ``train_dit.extra_sources`` adds other tasks)."""

    root: Path

    @property
    def checkpoint(self) -> Path:
        return self.root / "checkpoint.pt"

    @property
    def live(self) -> Path:
        return self.root / "dvclive"

    @property
    def metrics(self) -> Path:
        return self.root / "metrics.json"

    @property
    def evaluation(self) -> Path:
        """Per-task evaluation: ``<task>/metrics.json`` and ``<task>/samples/``."""
        return self.root / "eval"

    def task_metrics(self, task: str) -> Path:
        return self.evaluation / task / "metrics.json"

    def samples(self, task: str) -> Path:
        return self.evaluation / task / "samples"

    def sample(self, task: str, index: int) -> Path:
        return self.samples(task) / f"episode_{index:06d}.mcap"


@dataclass(frozen=True)
class TrainPolicyPaths:
    """``artifacts/<task>/train_policy/``: one folder per policy choice, plus the decoded camera
    frames every policy of the task trains from (``frame_cache/<dataset digest>/``)."""

    root: Path

    @property
    def frame_cache(self) -> Path:
        return self.root / "frame_cache"

    def policy(self, name: str) -> TrainedPolicyPaths:
        return TrainedPolicyPaths(self.root / name)


@dataclass(frozen=True)
class TrainedPolicyPaths:
    root: Path

    @property
    def pretrained_model(self) -> Path:
        """The final model, LeRobot's layout: config.json, model.safetensors, processors."""
        return self.root / "pretrained_model"

    @property
    def best_model(self) -> Path:
        """The model at the lowest held-out loss (same layout)."""
        return self.root / "best_model"

    @property
    def training_state(self) -> Path:
        """Weights, optimizer, scheduler, RNG and step of the last checkpoint (resume)."""
        return self.root / "training_state.pt"

    @property
    def live(self) -> Path:
        return self.root / "dvclive"

    @property
    def metrics(self) -> Path:
        return self.root / "metrics.json"


@dataclass(frozen=True)
class TrackerPaths:
    """``artifacts/<task>/train_tracker/``: the tracker and its evaluation."""

    root: Path

    @property
    def checkpoint(self) -> Path:
        """Policy, optimizer, normalizer, sampler, RNG, envs and iteration (resume)."""
        return self.root / "checkpoint.pt"

    @property
    def live(self) -> Path:
        return self.root / "dvclive"

    @property
    def metrics(self) -> Path:
        return self.root / "metrics.json"

    @property
    def episodes(self) -> Path:
        """Tracked episodes (MCAP) with their reference as a second set of frames."""
        return self.root / "episodes"


@dataclass(frozen=True)
class SourcePaths:
    root: Path

    @property
    def episode(self) -> Path:
        return self.root / "episode.mcap"

    @property
    def metrics(self) -> Path:
        return self.root / "metrics.json"


@dataclass(frozen=True)
class AnnotatePaths:
    root: Path

    @property
    def skills(self) -> Path:
        return self.root / "skills.json"

    @property
    def episode(self) -> Path:
        """The source episode with a ``/skills`` channel."""
        return self.root / "episode.mcap"


@dataclass(frozen=True)
class GeneratePaths:
    root: Path

    @property
    def trials(self) -> Path:
        """Per-trial results and episodes (kept across runs: resume)."""
        return self.root / "trials"

    @property
    def episodes(self) -> Path:
        """The accepted demos, in dataset order, with camera frames."""
        return self.root / "episodes"

    def episode(self, index: int) -> Path:
        return self.episodes / f"episode_{index:06d}.mcap"

    @property
    def dataset(self) -> Path:
        return self.root / "lerobot"

    @property
    def stats(self) -> Path:
        return self.root / "stats.json"

    @property
    def plots(self) -> Path:
        return self.root / "plots" / "trials.csv"


@dataclass(frozen=True)
class ExportGrootPaths:
    """``artifacts/<task>/export_groot/``: a dataset in Isaac-GR00T's LeRobot v2.1 layout."""

    root: Path

    @property
    def dataset(self) -> Path:
        return self.root / "gr00t_lerobot"

    @property
    def stats(self) -> Path:
        return self.root / "stats.json"


@dataclass(frozen=True)
class EvaluatePaths:
    """``artifacts/<task>/evaluate/<policy>/``: one policy's closed-loop evaluation."""

    root: Path

    @property
    def eval_info(self) -> Path:
        """LeRobot's ``lerobot-eval`` summary (with the per-episode rows)."""
        return self.root / "eval_info.json"

    @property
    def metrics(self) -> Path:
        return self.root / "metrics.json"

    @property
    def episodes(self) -> Path:
        return self.root / "episodes"

    def episode(self, index: int) -> Path:
        return self.episodes / f"episode_{index:06d}.mcap"

    @property
    def videos(self) -> Path:
        return self.root / "videos"

    def video(self, index: int, camera: str) -> Path:
        return self.videos / f"episode_{index:06d}_{camera}.mp4"

    @property
    def plots(self) -> Path:
        return self.root / "plots" / "episodes.csv"


@dataclass(frozen=True)
class ReportPaths:
    """``artifacts/report/``: the Markdown and HTML report over every task's metrics."""

    root: Path

    @property
    def markdown(self) -> Path:
        return self.root / "report.md"

    @property
    def html(self) -> Path:
        return self.root / "report.html"

    @property
    def figures(self) -> Path:
        return self.root / "figures"


@dataclass(frozen=True)
class ArtifactPaths:
    """Paths of one task's artifacts under ``root`` (``artifacts/`` or a sweep folder)."""

    root: Path
    task: str

    @classmethod
    def from_config(cls, artifacts_root: str | Path, task: str) -> ArtifactPaths:
        return cls(resolve(artifacts_root), task)

    @property
    def task_root(self) -> Path:
        return self.root / self.task

    @property
    def scene_check(self) -> SceneCheckPaths:
        return SceneCheckPaths(self.task_root / "scene_check")

    @property
    def render_dataset(self) -> RenderDatasetPaths:
        return RenderDatasetPaths(self.task_root / "render_dataset")

    @property
    def train_dit(self) -> TrainDitPaths:
        return TrainDitPaths(self.task_root / "train_dit")

    @property
    def train_policy(self) -> TrainPolicyPaths:
        return TrainPolicyPaths(self.task_root / "train_policy")

    @property
    def train_tracker(self) -> TrackerPaths:
        return TrackerPaths(self.task_root / "train_tracker")

    @property
    def source(self) -> SourcePaths:
        return SourcePaths(self.task_root / "source")

    @property
    def annotate_skills(self) -> AnnotatePaths:
        return AnnotatePaths(self.task_root / "annotate_skills")

    @property
    def generate_demos(self) -> GeneratePaths:
        return GeneratePaths(self.task_root / "generate_demos")

    @property
    def export_groot(self) -> ExportGrootPaths:
        return ExportGrootPaths(self.task_root / "export_groot")

    def evaluate(self, policy: str) -> EvaluatePaths:
        return EvaluatePaths(self.task_root / "evaluate" / policy)

    @property
    def report(self) -> ReportPaths:
        return ReportPaths(self.root / "report")

    def dataset_repo_id(self, stage: str) -> str:
        """LeRobot repo id of a dataset the project writes (local only, never pushed)."""
        return f"hoiforge/{self.task}_{stage}"
