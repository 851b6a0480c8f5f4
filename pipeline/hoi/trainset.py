"""From a loaded corpus to what ``train`` needs: the training windows of every task's key
actions, the generator (its conditions, normalisation and shape from those windows), and the
fingerprint a checkpoint is resumed under."""

from __future__ import annotations

import dataclasses
import hashlib
from dataclasses import dataclass

import numpy as np

from pipeline.hoi.bps import basis_points, bps_encode
from pipeline.hoi.corpus import TaskData
from pipeline.hoi.dataset import Normalizer, Sample, TaskContext, key_sequence, samples_of
from pipeline.hoi.dit.configuration_dit import DitShape
from pipeline.hoi.generator import HoiGenerator
from pipeline.hoi.keyactions import extract_key_actions, report
from pipeline.hoi.representation import HoiSequence
from pipeline.hoi.text import make_text_encoder
from pipeline.hoi.training import fingerprint

# The train settings a checkpoint depends on; more steps (or another cadence) resume the same run.
TRAINED_KEYS = ("batch_size", "lr", "weight_decay", "grad_clip", "ema_decay", "lr_schedule", "warmup_steps",
                "min_lr_ratio", "noise_max_fraction")  # fmt: skip


@dataclass
class TrainingSet:
    samples: list[Sample]  # every task's training windows, in corpus order
    train_keys: dict[str, list[HoiSequence]]  # task -> its training episodes' key sequences
    reports: dict[str, list[dict]]  # task -> key-action reports of its training episodes

    @property
    def data_fp(self) -> list[tuple[str, float]]:
        """A description of the windows for fingerprints and digests."""
        return [(s.task, float(np.round(s.x.sum(), 6))) for s in self.samples]


def training_set(corpus: dict[str, TaskData], tc) -> TrainingSet:
    """The key actions and training windows of the corpus's training episodes under ``tc``
    (``conf/train_dit``)."""
    samples, reports, train_keys = [], {}, {}
    for name, td in corpus.items():
        keys = train_keys[name] = [key_sequence(s, tc.keyactions, tc.window.keys) for s in td.train]
        samples += [x for k in keys for x in samples_of(k, name, tc.window)]
        reports[name] = [report(s, extract_key_actions(s, tc.keyactions), tc.keyactions).to_dict() for s in td.train]
    return TrainingSet(samples, train_keys, reports)


def build_generator(corpus: dict[str, TaskData], samples: list[Sample], tc) -> HoiGenerator:
    """A fresh generator for ``corpus``: text and BPS conditions per task, the normaliser fitted
    on ``samples`` (the model's initial weights take torch's global RNG)."""
    encoder = make_text_encoder(tc.text.encoder, tc.text.dim)
    basis = basis_points(tc.bps.points, tc.bps.radius, tc.bps.seed)
    contexts = {n: TaskContext(n, td.prompts, encoder.encode(td.prompts), bps_encode(td.shape, basis))
                for n, td in corpus.items()}  # fmt: skip
    like = next(iter(corpus.values())).train[0]
    shape = DitShape(samples[0].x.shape[1], tc.window.keys, tc.text.dim, tc.bps.points)
    names = {"joint_names": like.joint_names, "keypoint_names": like.keypoint_names}
    norm = Normalizer.fit(samples, tc.data.normalize)
    return HoiGenerator(tc.model, tc.diffusion, tc.window, shape, norm, contexts, basis, names)


def checkpoint_fingerprint(tc, data_fp: list, seed: int) -> str:
    """What a checkpoint depends on: the model, data and the ``TRAINED_KEYS`` of training (not
    evaluation, sampling, post-processing, the step count or the logging cadence), the windows and the seed."""
    trained = dataclasses.asdict(tc) | {"eval": None, "sampling": None, "postprocess": None}
    trained["train"] = {k: v for k, v in trained["train"].items() if k in TRAINED_KEYS}
    return fingerprint(trained, data_fp, seed)


def data_summary(sources, corpus: dict[str, TaskData], data_fp: list) -> dict:
    """What the model was trained on: sources, episode counts and a digest of the training
    windows (extra sources are no DVC dependencies: a change of their data shows here)."""
    return {
        "sources": [f"{s.task}/{s.stage}" for s in sources],
        "episodes": {n: {"train": len(td.train), "held_out": len(td.held_out)} for n, td in corpus.items()},
        "digest": hashlib.sha256(repr(data_fp).encode()).hexdigest()[:16],
    }
