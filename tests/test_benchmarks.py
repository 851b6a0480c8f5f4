"""The benchmark helpers: paired interleaved measurements, the code fingerprint, and the README
tables rendered from the results."""

from __future__ import annotations

import itertools

import pytest

from benchmarks import paired as paired_mod
from benchmarks import tables
from benchmarks.paired import paired, spread, summarize_pairs
from benchmarks.provenance import changed_files, code_files, file_hashes, fingerprint


class FakeClock:
    """Wall and CPU clocks that advance only when a block "runs" (deterministic timings)."""

    def __init__(self):
        self.wall = 0.0
        self.cpu = 0.0

    def run(self, wall: float, cpu: float) -> None:
        self.wall += wall
        self.cpu += cpu


@pytest.fixture
def clock(monkeypatch):
    c = FakeClock()
    monkeypatch.setattr(paired_mod, "_clocks", lambda: (c.wall, c.cpu))
    return c


def test_paired_ratio_survives_a_slow_spell(clock):
    # The candidate does a block in 2 s, the baseline in 1 s; a slow spell (another job) makes
    # three consecutive blocks 5x slower in wall time but not in CPU time. Best-of or
    # phase-after-phase timing would put the spell on one side; the paired median does not.
    slow = itertools.count()

    def block(seconds):
        factor = 5.0 if 6 <= next(slow) < 9 else 1.0
        clock.run(seconds * factor, seconds)

    order = []
    r = paired(lambda: (order.append("c"), block(2.0))[1], lambda: (order.append("b"), block(1.0))[1],
               blocks=10, warmup=1, work=3.0)  # fmt: skip
    assert order[:4] == ["c", "b", "b", "c"]  # A B, then B A
    assert r["blocks"] == 10
    assert r["ratio"] == pytest.approx(0.5)
    assert r["ratio_cpu"] == pytest.approx(0.5)
    assert r["ratio_iqr"][0] <= 0.5 <= r["ratio_iqr"][1]
    assert r["candidate"]["per_s"] == pytest.approx(1.5)  # 3 units of work in 2 s
    assert r["baseline"]["per_s"] == pytest.approx(3.0)


def test_paired_counts_returned_work(clock):
    def cand():
        clock.run(1.0, 1.0)
        return 10

    def base():
        clock.run(1.0, 1.0)
        return 40

    r = paired(cand, base, blocks=4, warmup=0)
    assert r["ratio"] == pytest.approx(0.25)
    assert r["candidate"]["per_s"] == pytest.approx(10.0)


def test_summarize_pairs_and_spread():
    r = summarize_pairs([1.0, 2.0, 3.0, 4.0], [2.0, 2.0, 2.0, 2.0])
    assert r["ratio"] == pytest.approx(1.25)
    assert r["ratio_iqr"] == pytest.approx([0.875, 1.625])
    assert r["blocks"] == 4
    assert "ratio_cpu" not in r
    assert spread([]) == {"median": None, "iqr": None, "n": 0}
    with pytest.raises(ValueError, match="3 candidate rates vs 2"):
        summarize_pairs([1.0, 2.0, 3.0], [1.0, 2.0])


def _project(tmp_path):
    """A tiny project: a benchmark importing pipeline.a (which lazily imports pipeline.b and
    names pipeline.c in a string, as registries do); pipeline.d is unrelated."""
    (tmp_path / "benchmarks").mkdir()
    (tmp_path / "benchmarks" / "__init__.py").write_text("")
    (tmp_path / "benchmarks" / "bench.py").write_text("import numpy\nfrom pipeline.a import f\n")
    pkg = tmp_path / "pipeline"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("def f():\n    from . import b\n    return 'pipeline.c'\n")
    (pkg / "b.py").write_text("X = 1\n")
    (pkg / "c.py").write_text("Y = 1\n")
    (pkg / "d.py").write_text("Z = 1\n")
    return tmp_path / "benchmarks" / "bench.py"


def test_fingerprint_follows_imported_code_only(tmp_path):
    bench = _project(tmp_path)
    names = {p.relative_to(tmp_path).as_posix() for p in code_files(bench, tmp_path)}
    assert names == {"benchmarks/bench.py", "pipeline/__init__.py", "pipeline/a.py", "pipeline/b.py", "pipeline/c.py"}
    before = fingerprint(bench, tmp_path)
    hashes = file_hashes(bench, tmp_path)
    (tmp_path / "pipeline" / "d.py").write_text("Z = 2\n")  # not imported: still fresh
    assert fingerprint(bench, tmp_path) == before
    b = tmp_path / "pipeline" / "b.py"
    b.write_text("X = 2\n")  # a transitive, lazily imported module changed
    changed = fingerprint(bench, tmp_path)
    assert changed != before
    assert changed_files(hashes, bench, tmp_path) == ["pipeline/b.py"]
    b.write_text("X = 1\n")  # reverted: content-based, so fresh again
    assert fingerprint(bench, tmp_path) == before


@pytest.mark.parametrize("name", sorted(tables.TABLES))
def test_readme_table_matches_its_result(name):
    text = tables.README.read_text()
    table = tables.current(text, name)
    assert table is not None, f"README.md has no <!-- table:{name} --> block"
    assert table == tables.TABLES[name](), (
        f"README.md table '{name}' differs from benchmarks/results/{name}.json: run `python benchmarks/tables.py`"
    )
