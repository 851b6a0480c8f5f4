"""What a generation run reports: ``stats.json`` (success rate, failure reasons, time per
accepted demo, rendering, the ablation settings) and the per-trial table behind its plot."""

from __future__ import annotations

from collections import Counter

from pipeline.artifacts.atomic import write_json_atomic, write_text_atomic
from pipeline.generate.trial import REASONS, TrialResult

ABLATIONS = ("motion_noise", "collision_check", "locomotion_interleaving")


def failure_counts(trials: list[TrialResult]) -> Counter:
    """Rejected trials by reason."""
    return Counter(r.reason for r in trials if not r.accepted)


def write_stats(cfg, out, trials: list[TrialResult], chosen: list[int], shaping: dict, render: dict) -> None:
    """``out.stats`` and ``out.plots`` (the ``generate_demos`` artifact paths) of ``trials`` (every
    trial considered), of which ``chosen`` made the dataset; ``shaping``: the trial-shaping
    settings (``run.shaping_settings``), ``render``: the dataset writer's statistics."""
    gen = cfg.generate_demos
    reasons = failure_counts(trials)
    sim_s = sum(r.sim_s for r in trials)
    wall = sum(getattr(r, "wall_s", 0.0) or 0.0 for r in trials)
    physics = sum(r.physics_wall_s for r in trials)
    n_ok = max(1, len(chosen))
    write_json_atomic(out.stats, {
        "task": cfg.task.name,
        "requested": gen.num_demos,
        "accepted": len(chosen),
        "attempts": len(trials),
        "generation_success_rate": len(chosen) / max(1, len(trials)),
        "failures": {r: reasons.get(r, 0) for r in REASONS},
        "sim_s_per_accepted": sim_s / n_ok,
        "wall_s_per_accepted": wall / n_ok,
        "physics_share": physics / wall if wall else None,
        "sim_s_per_wall_s": sim_s / wall if wall else None,
        **render,
        "ablations": {k: shaping[k] for k in ABLATIONS} | {"init_noise": shaping["init_noise"]},
    })  # fmt: skip
    rows = ["trial,accepted,sim_s,reason"] + [f"{r.trial},{int(r.accepted)},{r.sim_s:.2f},{r.reason}" for r in trials]
    write_text_atomic(out.plots, "\n".join(rows) + "\n")
