"""Synthetic HOI sequences and configs shared by the HOI tests (imported, not a conftest)."""

from __future__ import annotations

import itertools

import numpy as np

from pipeline.hoi import rotation as rot
from pipeline.hoi.keyactions import ErrorWeights, KeyActionConfig
from pipeline.hoi.representation import HoiSequence

KEYPOINTS = ["left_hand", "right_hand", "left_ankle", "left_heel", "left_toe",
             "right_ankle", "right_heel", "right_toe"]  # fmt: skip


def piecewise_linear(breaks: list[int], n: int = 61, joints: int = 5, seed: int = 0) -> HoiSequence:
    """Positions and joints linear between the frames ``breaks`` (random values there);
    constant rotations; contacts switching only at breaks."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) / 50.0
    knots = sorted({0, n - 1, *breaks})
    d = 3 + joints + 3 * len(KEYPOINTS) + 3

    def lin():
        vals = rng.normal(size=(len(knots), d))
        return np.stack([np.interp(t, t[knots], vals[:, j]) for j in range(d)], axis=1)

    x = lin()
    contacts = np.zeros((n, 4))
    for a, b in itertools.pairwise(knots):
        contacts[a:b] = rng.integers(0, 2, size=4)
    contacts[-1] = contacts[-2]
    r6 = rot.quat_to_6d(np.tile([0.9, 0.1, 0.2, 0.3], (n, 1)))
    return HoiSequence(
        t=t, root_pos=x[:, :3], root_rot=r6, joints=x[:, 3 : 3 + joints],
        keypoints=x[:, 3 + joints : -3].reshape(n, -1, 3), obj_pos=x[:, -3:], obj_rot=r6.copy(),
        contacts=contacts, joint_names=[f"j{i}" for i in range(joints)], keypoint_names=list(KEYPOINTS),
    )  # fmt: skip


def key_config(threshold: float = 1e-9, enabled: bool = True) -> KeyActionConfig:
    return KeyActionConfig(enabled, threshold, 0.0, "hold", ErrorWeights(2.0, 2.0, 1.0, 1.0, 0.5, 0.3, 0.5))


def tiny_generator(seqs: list[HoiSequence], win=None, hidden: int = 32, seed: int = 0):
    """A tiny generator over ``seqs`` (task 'toy', hashing text, box object) and its samples."""
    import torch

    from pipeline.hoi.bps import basis_points, bps_encode
    from pipeline.hoi.dataset import Normalizer, TaskContext, key_sequence, samples_of
    from pipeline.hoi.dit.configuration_dit import DiffusionConfig, DitConfig, DitShape
    from pipeline.hoi.generator import HoiGenerator
    from pipeline.hoi.geometry import ObjectShape, Primitive
    from pipeline.hoi.text import make_text_encoder
    from pipeline.hoi.windows import WindowConfig

    torch.manual_seed(seed)
    win = win or WindowConfig(8, 2, 3)
    keys = [key_sequence(s, key_config(0.01), win.keys) for s in seqs]
    samples = [x for k in keys for x in samples_of(k, "toy", win)]
    shape = ObjectShape([Primitive("box", np.array([0.1, 0.1, 0.1]), np.zeros(3), np.eye(3))])
    basis = basis_points(64, 0.5, 0)
    prompts = ["lift the box"]
    ctx = {
        "toy": TaskContext("toy", prompts, make_text_encoder("hashing", 16).encode(prompts), bps_encode(shape, basis))
    }
    dshape = DitShape(samples[0].x.shape[1], win.keys, 16, 64)
    names = {"joint_names": seqs[0].joint_names, "keypoint_names": seqs[0].keypoint_names}
    gen = HoiGenerator(DitConfig(hidden, 1, 2, 2.0, 0.0, 32), DiffusionConfig(20, "cosine"), win, dshape,
                       Normalizer.fit(samples), ctx, basis, names)  # fmt: skip
    return gen, samples, keys
