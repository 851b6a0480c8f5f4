"""README tables rendered from benchmark results, so a quoted figure is the committed JSON's.

Each table sits in README.md between ``<!-- table:NAME -->`` and ``<!-- /table:NAME -->``;
``tests/test_benchmark_results.py`` fails when one differs from its rendering. After
regenerating results:

    python benchmarks/tables.py          # rewrite the tables in README.md
    python benchmarks/tables.py --check  # exit 1 if any is out of date
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a plain script from anywhere

from pipeline.artifacts.atomic import write_text_atomic  # noqa: E402

RESULTS = ROOT / "benchmarks" / "results"
README = ROOT / "README.md"


def _load(name: str) -> dict:
    return json.loads((RESULTS / f"{name}.json").read_text())


def source_demos() -> str:
    r = _load("source_demos")
    rows = ["| task | demo | duration | frames | approach | onset | release |", "|---|---|---|---|---|---|---|"]
    for task, t in sorted(r["tasks"].items()):
        if "error" in t:
            rows.append(f"| {task} | error | | | | | |")
            continue
        w = t["worst_error_frames"]
        rows.append(f"| {task} | {'ok' if t['success'] else 'failed'} | {t['duration_s']:.1f} s | {t['frames']} | "
                    f"{w['approach_start']} | {w['contact_onset']} | {w['release']} |")  # fmt: skip
    return "\n".join(rows)


def _failures(f: dict[str, int]) -> str:
    return ", ".join(f"{n} {reason}" for reason, n in sorted(f.items()))


def _iqr(t: dict) -> str:
    iqr = t.get("efficiency_paired_iqr")
    return f"{iqr[0]:.2f}-{iqr[1]:.2f}" if iqr else ""


def generate() -> str:
    r = _load("generate")
    # The paired column (per-trial median and IQR) once the results carry it.
    has_pairs = any("efficiency_paired" in t for t in r["tasks"].values())
    cols = ["task", "success", "demos / CPU-min", "physics share", "efficiency"]
    cols += ["paired efficiency (IQR)"] * has_pairs + ["efficiency (CPU)", "failures"]
    rows = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for task, t in sorted(r["tasks"].items()):
        if "error" in t:
            rows.append(f"| {task} | error |" + " |" * (len(cols) - 2))
            continue
        cells = [task, f"{t['accepted']}/{t['trials']}", f"{t['demos_per_cpu_min']:.1f}",
                 f"{100 * t['physics_share']:.0f} %", f"{t['efficiency']:.2f}"]  # fmt: skip
        if has_pairs:
            cells.append(f"{t['efficiency_paired']:.2f} ({_iqr(t)})" if t.get("efficiency_paired") else "")
        cells += [f"{t['efficiency_cpu']:.2f}", _failures(t["failures"])]
        rows.append("| " + " | ".join(cells) + " |")
    return "\n".join(rows)


# dit.py --default-run's columns: (heading, metric key, scale, decimals), and its methods.
DIT_COLUMNS = (
    ("MPJPE mm", "mpjpe_mm", 1.0, 1),
    ("root cm", "root_pos_error_m", 100.0, 1),
    ("object cm", "obj_pos_error_m", 100.0, 2),
    ("waypoint xy cm", "waypoint_xy_error_m", 100.0, 1),
    ("final target cm", "final_target_error_m", 100.0, 1),
    ("hand contact F1", "contact_f1", 1.0, 2),
    ("foot sliding", "foot_sliding", 1.0, 2),
)
DIT_METHODS = {
    "model": "**DiT**",
    "retrieved_init": "aligned retrieval (the DiT's start, alone)",
    "nearest_neighbour": "nearest neighbour",
    "mean_trajectory": "mean trajectory",
}


def dit_default_run() -> str:
    """The default profile's train_dit stage run (``benchmarks/dit.py --default-run``), with the
    commit and profile it came from."""
    run = _load("dit").get("default_run")
    if run is None:
        return "Not measured yet: `python benchmarks/dit.py --default-run`, then `python benchmarks/tables.py`."
    ep = run["episodes"]
    rows = [
        f"`{run['command']}` (commit `{run['commit'][:12]}`, profile `{run['profile']}`, fresh artifacts root): "
        f"{ep['train']} training / {ep['held_out']} held-out demos, {run['train_steps']} steps, final loss "
        f"{run['final_loss']:.3f}, {run['train_wall_s'] / 60:.0f} min of training on {run['threads']} threads; "
        f"ground-truth foot sliding {run['gt_foot_sliding']:.2f}.",
        "",
        "| task | method | " + " | ".join(c[0] for c in DIT_COLUMNS) + " |",
        "|---|---|" + "---|" * len(DIT_COLUMNS),
    ]
    for method, label in DIT_METHODS.items():
        if method not in run["methods"]:  # retrieved_init: only with retrieval-initialised sampling
            continue
        m = run["methods"][method]
        cells = [f"{m[key] * scale:.{digits}f}" for _, key, scale, digits in DIT_COLUMNS]
        rows.append(f"| {run['task']} | {label} | " + " | ".join(cells) + " |")
    return "\n".join(rows)


TABLES: dict[str, Callable[[], str]] = {
    "source_demos": source_demos,
    "generate": generate,
    "dit_default_run": dit_default_run,
}


def _block(name: str) -> re.Pattern:
    return re.compile(rf"(<!-- table:{name} -->\n)(.*?)(\n<!-- /table:{name} -->)", re.S)


def current(text: str, name: str) -> str | None:
    """The table ``name`` as it stands in ``text`` (None: no markers)."""
    m = _block(name).search(text)
    return m.group(2) if m else None


def rewrite(text: str) -> str:
    for name, render in TABLES.items():
        text = _block(name).sub(lambda m, r=render: m.group(1) + r() + m.group(3), text)
    return text


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only report tables that differ (exit 1)")
    args = ap.parse_args()
    text = README.read_text()
    stale = [n for n, render in TABLES.items() if current(text, n) not in (None, render())]
    if args.check:
        for n in stale:
            print(f"README.md table '{n}' differs from benchmarks/results/{n}.json")
        return 1 if stale else 0
    if stale:
        write_text_atomic(README, rewrite(text))
    print(f"README.md: {len(stale)} table(s) rewritten")
    return 0


if __name__ == "__main__":
    sys.exit(main())
