"""Source-demo and annotation report: every task's scripted demo in physics, and automatic
annotation measured against MuJoCo's own contacts.

For each task: run the scripted source demo on the nominal layout (success, duration, frames),
annotate it, and compare each skill's boundaries with the truth from the recorded states
(``pipeline/skills/truth.py``): contact onset and release within +-3 frames and approach start
within +-5 frames at the state rate are the targets. Writes benchmarks/results/source_demos.json.

    python benchmarks/source_demos.py [--tasks box_lift,push_button]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a plain script from anywhere

from benchmarks.report import write_result  # noqa: E402
from pipeline.artifacts.mcap_episode import read_episode  # noqa: E402
from pipeline.artifacts.paths import ArtifactPaths  # noqa: E402
from pipeline.config.compose import compose  # noqa: E402
from pipeline.config.validate import validate  # noqa: E402
from pipeline.paths import TASKS_DIR  # noqa: E402
from pipeline.sim.scene import build_scene  # noqa: E402
from pipeline.skills.annotate import annotate_source  # noqa: E402
from pipeline.skills.truth import annotation_errors, true_events  # noqa: E402
from pipeline.sources.demo import record_source_demo  # noqa: E402

TOLERANCE = {"approach_start": 5, "contact_onset": 3, "release": 3}  # frames


def demo_report(task: str, root: Path, profile: str = "default") -> dict:
    """Run ``task``'s scripted demo and its annotation under ``root``; measure both."""
    overrides = [f"task={task}", f"profile={profile}"]
    cfg, choices = compose(overrides, return_choices=True)
    cfg = validate(cfg, "conf/", choices=choices, overrides=overrides)
    paths = ArtifactPaths(root, task)
    w0 = time.perf_counter()
    record_source_demo(cfg, paths)
    wall = time.perf_counter() - w0
    annotate_source(cfg, paths)
    episode = read_episode(paths.source.episode)
    doc = json.loads(paths.annotate_skills.skills.read_text())
    frames = len(episode.streams["/state/qpos"].t)
    truth = true_events(episode, build_scene(cfg.robot, cfg.task, cfg.sim), cfg.annotate_skills.object_speed)
    settle = round(cfg.control.facade.walk_to.settle_s * cfg.sim.state_hz)
    errors = annotation_errors(doc, truth, episode.meta.extra["script"], frames, settle)
    worst = {k: max(abs(e[k]) for e in errors.values()) for k in TOLERANCE}
    return {
        "success": bool(episode.meta.extra.get("success_ever")),
        "duration_s": float(episode.streams["/state/qpos"].t[-1]),
        "frames": frames,
        "demo_wall_s": wall,
        "skills": {s["name"]: {k: s[k] for k in ("approach_start", "contact_onset", "release")} for s in doc["skills"]},
        "dag_order": doc["dag"]["order"],
        "errors_frames": errors,
        "worst_error_frames": worst,
        "within_tolerance": all(worst[k] <= TOLERANCE[k] for k in TOLERANCE),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tasks", default=",".join(sorted(p.stem for p in TASKS_DIR.glob("*.yaml"))))
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "source_demos.json"))
    args = ap.parse_args()
    tasks: dict[str, dict] = {}
    with tempfile.TemporaryDirectory(prefix="hoiforge-demos-") as tmp:
        for task in args.tasks.split(","):
            try:
                tasks[task] = demo_report(task, Path(tmp))
            except Exception as exc:  # a failing demo is a row of the report, not the end of it
                traceback.print_exc()
                tasks[task] = {"success": False, "error": f"{type(exc).__name__}: {exc}".splitlines()[0]}
    print(f"{'task':24s} {'ok':3s} {'dur s':>6s} {'frames':>6s}  worst error (approach/onset/release)")
    for task, r in tasks.items():
        if "error" in r:
            print(f"{task:24s} no   {r['error']}")
            continue
        w = r["worst_error_frames"]
        print(f"{task:24s} {'yes' if r['success'] else 'no':3s} {r['duration_s']:6.1f} {r['frames']:6d}  "
              f"{w['approach_start']}/{w['contact_onset']}/{w['release']}"
              f"{'' if r['within_tolerance'] else '  (over tolerance)'}")  # fmt: skip
    summary = {"tasks": len(tasks), "demos_succeeded": sum(bool(r.get("success")) for r in tasks.values()),
               "annotation_within_tolerance": sum(bool(r.get("within_tolerance")) for r in tasks.values()),
               "tolerance_frames": TOLERANCE}  # fmt: skip
    print(f"wrote {write_result(args.out, {'benchmark': 'source_demos', 'tasks': tasks, 'summary': summary})}")


if __name__ == "__main__":
    main()
