"""DVCLive curves resume after a kill that cut DVCLive's own files mid-write."""

from __future__ import annotations

import json

from pipeline.artifacts.live import open_live


def test_resume_after_a_cut_summary_and_a_half_line(tmp_path):
    live_dir = tmp_path / "dvclive"
    live = open_live(live_dir, resume=False)
    for step in range(3):
        live.step = step
        live.log_metric("train/loss", 1.0 / (step + 1))
    live.end()
    (live_dir / "metrics.json").write_text("")  # killed while DVCLive rewrote its summary
    curve = next(live_dir.rglob("loss.tsv"))
    curve.write_bytes(curve.read_bytes() + b"3\t0.2")  # killed mid-append
    live = open_live(live_dir, resume=True)
    live.step = 3
    live.log_metric("train/loss", 0.25)
    live.end()
    header, *rows = (line.split("\t") for line in curve.read_text().splitlines())
    steps = [row[header.index("step")] for row in rows]
    assert steps == ["0", "1", "2", "3"]
    assert json.loads((live_dir / "metrics.json").read_text())["train"]["loss"] == 0.25
