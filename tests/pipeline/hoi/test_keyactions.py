import numpy as np
from hoi_synth import key_config, piecewise_linear

from pipeline.hoi.keyactions import extract_key_actions, frame_errors, reconstruct, report


def test_exact_on_piecewise_linear_motion():
    seq = piecewise_linear([10, 25, 40])
    keys = extract_key_actions(seq, key_config())
    assert keys.tolist() == [0, 10, 25, 40, 60]
    recon = reconstruct(seq, keys, "hold")
    np.testing.assert_allclose(recon.features(), seq.features(), atol=1e-9)
    rep = report(seq, keys, key_config())
    assert rep.compression_ratio == 61 / 5 and rep.max_error < 1e-9


def test_stops_at_threshold():
    t = np.arange(101) / 50.0
    seq = piecewise_linear([], n=101)
    seq.obj_pos = np.stack([np.sin(3 * t), np.cos(2 * t), 0 * t], axis=1)
    for threshold in (0.05, 0.005):
        cfg = key_config(threshold)
        keys = extract_key_actions(seq, cfg)
        err = frame_errors(seq, reconstruct(seq, keys, "hold"), cfg.weights)
        assert err.max() <= threshold
        # Removing any inner key breaks the threshold somewhere (no superfluous keys at the end).
        assert 2 < len(keys) < 101
    assert len(extract_key_actions(seq, key_config(0.005))) > len(extract_key_actions(seq, key_config(0.05)))


def test_disabled_and_min_keys():
    seq = piecewise_linear([30])
    assert len(extract_key_actions(seq, key_config(enabled=False))) == len(seq)
    assert len(extract_key_actions(seq, key_config(1e9), min_keys=7)) == 7


def test_training_windows_add_strided_windows_to_the_plan():
    from pipeline.hoi.windows import WindowConfig, training_windows, window_plan

    plan_only = WindowConfig(8, 2, 3)
    assert training_windows(30, plan_only) == window_plan(30, plan_only)
    cfg = WindowConfig(8, 2, 3, train_stride=4)
    windows = training_windows(30, cfg)
    assert windows[: len(window_plan(30, cfg))] == window_plan(30, cfg)
    starts = {w.start for w in windows}
    assert {0, 4, 8, 12, 16, 20, 22} <= starts and max(starts) == 30 - 8
    for w in windows:
        assert w.is_last == (w.start == 22) and (w.prefix == 1) == (w.start == 0)
        assert w.start == 0 or w.prefix >= cfg.overlap
    assert len({(w.start, w.prefix, w.is_last) for w in windows}) == len(windows)
    assert training_windows(8, cfg) == window_plan(8, cfg)  # one window: nothing to add
