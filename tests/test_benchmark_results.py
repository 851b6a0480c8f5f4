"""Committed benchmark results describe the current code.

A result records a content fingerprint of the benchmark and every project module it imports
(``benchmarks/provenance.py``); when that code changes, the figure is stale until the
benchmark is re-run. Cheap: the fingerprint parses imports with ``ast`` and imports nothing.
"""

from __future__ import annotations

import json

import pytest

from benchmarks.provenance import ROOT, changed_files, fingerprint

RESULTS = sorted((ROOT / "benchmarks" / "results").glob("*.json"))


@pytest.mark.parametrize("path", RESULTS, ids=lambda p: p.stem)
def test_result_measured_on_current_code(path):
    prov = json.loads(path.read_text()).get("provenance")
    rerun = f"benchmarks/run_all.sh {path.stem}"
    assert prov, f"{path.name} records no provenance (measured before fingerprints): re-run `{rerun}`"
    script = ROOT / prov["benchmark"]
    assert script.is_file(), f"{path.name}: its benchmark {prov['benchmark']} is gone"
    if fingerprint(script) != prov["fingerprint"]:
        changed = changed_files(prov["file_hashes"], script) if "file_hashes" in prov else []
        shown = ", ".join(changed[:8]) + (f" and {len(changed) - 8} more" if len(changed) > 8 else "")
        pytest.fail(
            f"{path.name} is stale: code that {prov['benchmark']} times changed since it was measured "
            f"(at {str(prov['commit'])[:10]}{': ' + shown if shown else ''}); re-run `{rerun}` "
            f"(it was `{prov['command']}`)"
        )
