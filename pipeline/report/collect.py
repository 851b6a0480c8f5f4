"""What the report is made of, read from the metrics files the stages write (never typed in):
generation statistics, closed-loop evaluations, DiT held-out metrics, training curves and a
rollout's frames, per task under an artifacts root."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pipeline.artifacts.paths import ArtifactPaths

NOT_TASKS = {"report", "sweeps"}


@dataclass
class ReportData:
    tasks: list[str]
    generation: dict[str, dict] = field(default_factory=dict)  # task -> generate_demos/stats.json
    evaluations: dict[str, dict[str, dict]] = field(default_factory=dict)  # task -> policy -> eval_info
    dit: dict[str, dict] = field(default_factory=dict)  # group -> train_dit/metrics.json
    curves: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)  # name -> (step, loss)
    strips: dict[str, tuple[str, list[np.ndarray], list[str]]] = field(default_factory=dict)  # task -> policy, frames


def _json(path: Path) -> dict | None:
    return json.loads(path.read_text()) if path.is_file() else None


def _tsv(path: Path) -> tuple[np.ndarray, np.ndarray] | None:
    rows = [ln.split("\t") for ln in path.read_text().splitlines()[1:] if ln.strip()]
    if not rows:
        return None
    data = np.array([[float(r[0]), float(r[-1])] for r in rows])
    return data[:, 0], data[:, 1]


def find_tasks(root: Path) -> list[str]:
    if not root.is_dir():
        return []
    return sorted(
        d.name for d in root.iterdir() if d.is_dir() and d.name not in NOT_TASKS and not d.name.startswith(".")
    )


def collect(root: Path, tasks: list[str], strip_frames: int) -> ReportData:
    data = ReportData(tasks or find_tasks(root))
    for task in data.tasks:
        paths = ArtifactPaths(root, task)
        stats = _json(paths.generate_demos.stats)
        if stats is not None:
            data.generation[task] = stats
        evals = sorted(paths.task_root.glob("evaluate/*/eval_info.json"))
        for info_path in evals:
            data.evaluations.setdefault(task, {})[info_path.parent.name] = json.loads(info_path.read_text())
        dit = _json(paths.train_dit.metrics)
        if dit is not None:
            data.dit[task] = dit
        loss = paths.train_dit.live / "plots" / "metrics" / "train" / "loss.tsv"
        if loss.is_file() and (curve := _tsv(loss)) is not None:
            data.curves[f"{task} train_dit"] = curve
        for tsv in sorted(paths.train_policy.root.glob("*/**/dvclive/plots/metrics/**/*loss*.tsv")):
            if (curve := _tsv(tsv)) is not None:
                data.curves[f"{task} train_policy {tsv.relative_to(paths.train_policy.root).parts[0]}"] = curve
        strip = _strip(paths, data.evaluations.get(task, {}), strip_frames)
        if strip is not None:
            data.strips[task] = strip
    return data


def _strip(paths: ArtifactPaths, evals: dict[str, dict], n: int):
    """``n`` evenly spaced frames of the first third-person rollout video (a trained policy's
    before the replay check's)."""
    import av

    for policy in sorted(evals, key=lambda p: (p == "replay", p)):
        videos = [v for v in evals[policy].get("video_paths", []) if "third_person" in v]
        if not videos:
            continue
        path = paths.evaluate(policy).root / videos[0]
        if not path.is_file():
            continue
        with av.open(str(path)) as c:
            fps = float(c.streams.video[0].average_rate or 25)
            frames = [f.to_ndarray(format="rgb24") for f in c.decode(video=0)]
        if not frames:
            continue
        idx = np.linspace(0, len(frames) - 1, max(1, n)).round().astype(int)
        return policy, [frames[i] for i in idx], [f"t = {i / fps:.1f} s" for i in idx]
    return None
