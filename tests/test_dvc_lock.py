"""The committed dvc.lock is current: what it records for a stage is what that stage's deps,
params and command are now (its outputs are not checked: artifacts are not committed).

dvc.lock comes from real runs only, so it lists the stages whose inputs rarely change and that
every checkout runs anyway (``fetch_model``); after changing one of them, run ``dvc repro NAME``
and commit the lock. See the README (Driving the pipeline).
"""

from __future__ import annotations

import yaml

from pipeline.paths import PROJECT_ROOT


def test_the_committed_lock_is_current_for_the_stages_it_lists():
    from dvc.repo import Repo

    lock = yaml.safe_load((PROJECT_ROOT / "dvc.lock").read_text())["stages"]
    stages = yaml.safe_load((PROJECT_ROOT / "dvc.yaml").read_text())["stages"]
    assert set(lock) <= set(stages), f"dvc.lock lists stages dvc.yaml does not: {set(lock) - set(stages)}"
    with Repo(str(PROJECT_ROOT)) as repo:
        status = repo.status(targets=sorted(lock))
    stale = {
        name: [s for s in changes if not (isinstance(s, dict) and set(s) == {"changed outs"})]
        for name, changes in status.items()
    }
    stale = {name: changes for name, changes in stale.items() if changes}
    assert not stale, f"dvc.lock is out of date: {stale}; run `dvc repro {' '.join(stale)}` and commit dvc.lock"
