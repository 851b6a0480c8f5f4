"""A run interrupted after a checkpoint resumes to the same result as an uninterrupted one."""

from __future__ import annotations

import dataclasses

import torch

from pipeline.tracker.train import Trainer


def _cfg(tracker_cfg, iterations):
    tc = tracker_cfg.train_tracker
    return dataclasses.replace(tc, ppo=dataclasses.replace(tc.ppo, iterations=iterations, checkpoint_every=2))


def test_resume_matches_uninterrupted(tmp_path, library, tracker_cfg):
    full = Trainer(library, _cfg(tracker_cfg, 4), 0, tmp_path / "a.pt", None, "fp")
    ref = full.run(resume=False).ac.state_dict()
    # "killed" after iteration 2: a fresh process sees only the checkpoint
    Trainer(library, _cfg(tracker_cfg, 2), 0, tmp_path / "b.pt", None, "fp").run(resume=False)
    resumed = Trainer(library, _cfg(tracker_cfg, 4), 0, tmp_path / "b.pt", None, "fp")
    result = resumed.run(resume=True)
    assert result.resumed_from == 2 and result.ppo["iterations"] == 4
    for k, v in ref.items():
        assert torch.equal(v, result.ac.state_dict()[k]), k
    # another fingerprint (other settings) does not resume
    other = Trainer(library, _cfg(tracker_cfg, 2), 0, tmp_path / "b.pt", None, "other").run(resume=True)
    assert other.resumed_from is None
