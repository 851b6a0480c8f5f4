"""The report: built from the metrics files under an artifacts root (the numbers in its tables
are the files'), one Markdown file and a self-contained HTML page that a headless browser
renders with its tables and every figure."""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest

from pipeline.artifacts.atomic import write_json_atomic
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.evaluate.video import write_mp4
from stages import report
from tests.conftest import load_config

CHROMIUM = next((shutil.which(n) for n in ("chromium", "chromium-browser", "google-chrome") if shutil.which(n)), None)


@pytest.fixture
def artifacts(tmp_path):
    """Two tasks' metrics files as the stages write them (generation statistics, an
    evaluation with a rollout video, a DiT summary and its loss curve)."""
    root = tmp_path / "artifacts"
    for task, accepted, psr in (("box_lift", 9, 0.75), ("push_button", 7, 0.4)):
        paths = ArtifactPaths(root, task)
        write_json_atomic(paths.generate_demos.stats, {"accepted": accepted, "attempts": 10,
                          "generation_success_rate": accepted / 10, "failures": {"fell": 10 - accepted},
                          "wall_s_per_accepted": 3.5})  # fmt: skip
        ev = paths.evaluate("act")
        frames = [np.full((48, 64, 3), 10 * k, np.uint8) for k in range(20)]
        write_mp4(ev.video(0, "third_person"), frames, 25)
        write_json_atomic(ev.eval_info, {"episodes": 20, "psr_ever": psr, "psr_final": psr / 2, "eval_s": 321.0,
                                         "rollout_rtf": 4.2, "failures": {"timeout": 5},
                                         "video_paths": ["videos/episode_000000_third_person.mp4"]})  # fmt: skip
    dit = ArtifactPaths(root, "box_lift").train_dit
    write_json_atomic(dit.metrics, {"tasks": {"box_lift": {"model": {"mpjpe_mm": 123.4, "contact_f1": 0.5}}}})
    loss = dit.live / "plots" / "metrics" / "train" / "loss.tsv"
    loss.parent.mkdir(parents=True)
    loss.write_text("step\tloss\n10\t0.9\n20\t0.5\n30\t0.3\n")
    return root


def test_report_tables_come_from_the_metrics_files(artifacts):
    cfg = load_config(f"artifacts_root={artifacts}")
    report.run(cfg, ArtifactPaths(artifacts, cfg.task.name))
    out = ArtifactPaths(artifacts, "box_lift").report
    md = out.markdown.read_text()
    assert "| box_lift | act | 20 | 0.75 | 0.375 | timeout 5 | 4.2 | 321 |" in md
    assert "| push_button | act | 20 | 0.4 | 0.2 | timeout 5 | 4.2 | 321 |" in md
    assert "| box_lift | 9 | 10 | 0.9 | fell 1 | 3.5 |" in md
    assert "| box_lift | box_lift | model | 123 | 0.5 |" in md
    # The Diffusion Policy row has no measurement here: no number is invented for it.
    assert "| HumanoidMimicGen | Diffusion Policy | 0.51 | – | not run |" in md
    figs = sorted(p.name for p in out.figures.iterdir())
    assert figs == ["generation.png", "loss.png", "psr.png", "strip_box_lift.png", "strip_push_button.png"]
    for name in figs:
        assert f"](figures/{name})" in md
        assert (out.figures / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    page = out.html.read_text()
    assert page.count('src="data:image/png;base64,') == len(figs) and "figures/" not in page.split("<body>")[1]


@pytest.mark.skipif(CHROMIUM is None, reason="no Chromium (scripts/setup_system.sh installs it)")
def test_report_renders_in_headless_chromium(artifacts, tmp_path):
    cfg = load_config(f"artifacts_root={artifacts}")
    report.run(cfg, ArtifactPaths(artifacts, cfg.task.name))
    page = ArtifactPaths(artifacts, "box_lift").report.html
    # A copy of the page alone (self-contained: nothing beside it), with a script that records
    # what the browser laid out: decoded images and their sizes, the tables' rows.
    probe = tmp_path / "probe.html"
    probe.write_text(
        page.read_text().replace(
            "</body>",
            """<script>
window.addEventListener('load', () => {
  const imgs = [...document.images];
  document.body.setAttribute('data-images', imgs.length);
  document.body.setAttribute('data-decoded', imgs.filter(i => i.complete && i.naturalWidth > 0).length);
  document.body.setAttribute('data-rows', document.querySelectorAll('table tr').length);
});</script></body>""",
        )
    )
    proc = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--virtual-time-budget=5000",
                           "--dump-dom", probe.as_uri()], capture_output=True, text=True, timeout=120)  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-2000:]
    dom = proc.stdout
    images = int(dom.split('data-images="')[1].split('"')[0])
    decoded = int(dom.split('data-decoded="')[1].split('"')[0])
    rows = int(dom.split('data-rows="')[1].split('"')[0])
    assert images == 5 and decoded == images
    assert rows >= 2 + 1 + 7 + 1 + 2 + 1 + 1 + 1  # every table's header and rows
    assert "Closed-loop policy success" in dom and "0.75" in dom
