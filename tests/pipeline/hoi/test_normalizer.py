import numpy as np
import pytest

from pipeline.hoi.dataset import Normalizer, Sample


def _samples() -> list[Sample]:
    rng = np.random.default_rng(0)
    small = [Sample(rng.normal(1.0, 0.05, (6, 3)).astype(np.float32), np.zeros((6, 3)), "a") for _ in range(4)]
    large = [Sample(rng.normal(-2.0, 3.0, (6, 3)).astype(np.float32), np.zeros((6, 3)), "b") for _ in range(4)]
    return small + large


def test_per_task_statistics_standardize_each_task():
    samples = _samples()
    norm = Normalizer.fit(samples, "per_task")
    for task in ("a", "b"):
        x = np.concatenate([norm.norm(s.x, task) for s in samples if s.task == task])
        np.testing.assert_allclose(x.mean(axis=0), 0.0, atol=1e-5)
        np.testing.assert_allclose(x.std(axis=0), 1.0, atol=1e-4)
        np.testing.assert_allclose(norm.denorm(norm.norm(samples[0].x, task), task), samples[0].x, atol=1e-5)
    # Shared: one set, so the small task stays a small part of the scale.
    shared = Normalizer.fit(samples, "shared")
    np.testing.assert_array_equal(shared.std["a"], shared.std["b"])
    small = np.concatenate([shared.norm(s.x, "a") for s in samples if s.task == "a"])
    assert small.std(axis=0).max() < 0.1


def test_state_round_trip_and_unknown_mode():
    norm = Normalizer.fit(_samples())
    clone = Normalizer.from_state(norm.state())
    for task in ("a", "b"):
        np.testing.assert_array_equal(clone.mean[task], norm.mean[task])
        np.testing.assert_array_equal(clone.std[task], norm.std[task])
    with pytest.raises(ValueError, match=r"'global' is not a valid Normalization"):
        Normalizer.fit(_samples(), "global")
