"""The report's two forms from one ``ReportData``: Markdown (figures as PNG files beside it)
and one self-contained HTML page (the same tables, the figures inlined as data URIs)."""

from __future__ import annotations

import base64
import html
from pathlib import Path

from pipeline.artifacts.atomic import atomic_path, write_text_atomic
from pipeline.report import figures
from pipeline.report.collect import ReportData

DIT_COLUMNS = ("mpjpe_mm", "contact_f1", "foot_sliding", "penetration_mm", "obj_pos_error_m")


def _fmt(v) -> str:
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.3g}"
    return str(v)


class Section:
    def __init__(self, title: str, text: str = ""):
        self.title, self.text = title, text
        self.tables: list[tuple[list[str], list[list]]] = []
        self.images: list[tuple[str, str]] = []  # (file name in figures/, caption)


def build_sections(data: ReportData, published, fig_dir: Path) -> list[Section]:
    out = []
    # ---------------------------------------------------------------- evaluation
    s = Section("Closed-loop policy success (evaluate)",
                "Episode i starts where generation trial i did; success = the task predicate held at some "
                "step (ever) / at the end of the horizon (final). `replay` plays the generated demos back: "
                "its rate checks the harness against generation.")  # fmt: skip
    rows, policies = [], sorted({p for ev in data.evaluations.values() for p in ev})
    for task in data.tasks:
        for policy, info in sorted(data.evaluations.get(task, {}).items()):
            fails = ", ".join(f"{k} {v}" for k, v in info.get("failures", {}).items() if v) or "–"
            rows.append([task, policy, info["episodes"], info["psr_ever"], info["psr_final"], fails,
                         info.get("rollout_rtf"), info["eval_s"]])  # fmt: skip
    if rows:
        s.tables.append((["task", "policy", "episodes", "PSR ever", "PSR final", "failures", "rollout RTF",
                          "eval s"], rows))  # fmt: skip
        tasks = [t for t in data.tasks if t in data.evaluations]
        series = {p: [data.evaluations[t].get(p, {}).get("psr_ever") for t in tasks] for p in policies}
        figures.bar_chart(fig_dir / "psr.png", "Policy success rate (ever) per task and policy", tasks, series, "PSR")
        s.images.append(("psr.png", "PSR (ever) per task and policy"))
    else:
        s.text += " No evaluation has run yet."
    out.append(s)
    # ------------------------------------------------------------- published rows
    if published:
        s = Section("Published results beside this project's",
                    "Average PSR over the paper's nine tasks (1000 demos per task, GPU training) next to this "
                    "project's mean PSR over the evaluated tasks for the same policy on the current configuration. "
                    "Rows without a measurement need their experiment.")  # fmt: skip
        rows = []
        for r in published:
            measured = [data.evaluations[t][r.policy]["psr_ever"] for t in data.evaluations
                        if r.policy and r.policy in data.evaluations[t]]  # fmt: skip
            value = sum(measured) / len(measured) if measured else None
            rows.append([r.paper, r.row, r.psr, value, len(measured) if measured else "not run", r.command])
        s.tables.append((["paper", "row", "published PSR", "measured PSR", "tasks", "how to run"], rows))
        out.append(s)
    # ----------------------------------------------------------------- generation
    s = Section("Demo generation (generate_demos)")
    if data.generation:
        rows = []
        for task, st in sorted(data.generation.items()):
            fails = ", ".join(f"{k} {v}" for k, v in st.get("failures", {}).items() if v) or "–"
            rows.append([task, st["accepted"], st["attempts"], st["generation_success_rate"], fails,
                         st.get("wall_s_per_accepted")])  # fmt: skip
        s.tables.append((["task", "accepted", "attempts", "success rate", "failures", "wall s per demo"], rows))
        tasks = sorted(data.generation)
        figures.bar_chart(fig_dir / "generation.png", "Generation success rate per task", tasks,
                          {"success rate": [data.generation[t]["generation_success_rate"] for t in tasks]})  # fmt: skip
        s.images.append(("generation.png", "Generation success rate"))
    else:
        s.text = "No generation statistics yet."
    out.append(s)
    # ------------------------------------------------------------------ DiT / HOI
    s = Section("Motion generation (train_dit, held-out episodes)")
    rows = []
    for group, m in sorted(data.dit.items()):
        for task, t in sorted(m.get("tasks", {}).items()):
            for method in ("model", "nearest_neighbour", "mean_trajectory"):
                if method in t:
                    rows.append([group, task, method, *(t[method].get(c) for c in DIT_COLUMNS)])
    if rows:
        s.tables.append((["model", "task", "method", *DIT_COLUMNS], rows))
    else:
        s.text = "No train_dit metrics yet."
    out.append(s)
    # ------------------------------------------------------------ tracker / mutual
    none = "No tracker metrics under this artifacts root (the tracker and mutual stages have not run)."
    out.append(Section("Tracker success per mutual fine-tuning round", none))
    # --------------------------------------------------------------------- curves
    s = Section("Training curves")
    if data.curves:
        figures.line_chart(fig_dir / "loss.png", "Training loss", data.curves, "step", "loss", log_y=True)
        s.images.append(("loss.png", "Training losses (log10)"))
    else:
        s.text = "No training curves yet."
    out.append(s)
    # --------------------------------------------------------------------- strips
    s = Section("Rollouts")
    for task, (policy, frames, labels) in sorted(data.strips.items()):
        name = f"strip_{task}.png"
        figures.frame_strip(fig_dir / name, frames, labels)
        s.images.append((name, f"{task}: the first rollout of {policy} (third person)"))
    if not data.strips:
        s.text = "No rollout videos yet."
    out.append(s)
    return out


def markdown(sections: list[Section]) -> str:
    lines = ["# hoiforge report", ""]
    for s in sections:
        lines += [f"## {s.title}", ""]
        if s.text:
            lines += [s.text, ""]
        for header, rows in s.tables:
            lines.append("| " + " | ".join(header) + " |")
            lines.append("|" + "---|" * len(header))
            lines += ["| " + " | ".join(_fmt(v).replace("|", "\\|") for v in row) + " |" for row in rows]
            lines.append("")
        for name, caption in s.images:
            lines += [f"![{caption}](figures/{name})", ""]
    return "\n".join(lines)


def html_page(sections: list[Section], fig_dir: Path) -> str:
    e = html.escape
    parts = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8"><title>hoiforge report</title>',
             "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em}"
             "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:4px 8px;"
             "text-align:left}th{background:#f0f0f0}img{max-width:100%}figure{margin:1em 0}</style>",
             "</head><body><h1>hoiforge report</h1>"]  # fmt: skip
    for s in sections:
        parts.append(f"<section><h2>{e(s.title)}</h2>")
        if s.text:
            parts.append(f"<p>{e(s.text)}</p>")
        for header, rows in s.tables:
            parts.append("<table><thead><tr>" + "".join(f"<th>{e(h)}</th>" for h in header) + "</tr></thead><tbody>")
            parts += ["<tr>" + "".join(f"<td>{e(_fmt(v))}</td>" for v in row) + "</tr>" for row in rows]
            parts.append("</tbody></table>")
        for name, caption in s.images:
            b64 = base64.b64encode((fig_dir / name).read_bytes()).decode()
            parts.append(f'<figure><img alt="{e(caption)}" src="data:image/png;base64,{b64}">'
                         f"<figcaption>{e(caption)}</figcaption></figure>")  # fmt: skip
        parts.append("</section>")
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def write_report(data: ReportData, published, out) -> None:
    """``out``: ReportPaths. The figures folder is replaced whole; the pages after it."""
    with atomic_path(out.figures) as fig_dir:
        fig_dir.mkdir(parents=True)
        sections = build_sections(data, published, fig_dir)
    write_text_atomic(out.markdown, markdown(sections))
    write_text_atomic(out.html, html_page(sections, out.figures))
