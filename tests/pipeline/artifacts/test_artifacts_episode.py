"""Validation of the in-memory episode model."""

import numpy as np
import pytest

from pipeline.artifacts.episode import (
    Episode,
    EpisodeMeta,
    Event,
    ImageStream,
    Stream,
    TransformStream,
)


def test_stream_valid_and_column():
    s = Stream([0.0, 0.5], np.array([[1.0, 2.0], [3.0, 4.0]], dtype=np.float32), ["a", "b"])
    assert s.data.dtype == np.float64
    assert len(s) == 2
    np.testing.assert_array_equal(s.column("b"), [2.0, 4.0])
    with pytest.raises(KeyError, match="no column 'c'"):
        s.column("c")


@pytest.mark.parametrize(
    ("t", "data", "names", "match"),
    [
        ([0.0, 0.0], np.zeros((2, 1)), ["a"], "strictly increasing"),
        ([0.0, float("nan")], np.zeros((2, 1)), ["a"], "NaN"),
        ([0.0, 1.0], np.zeros((3, 1)), ["a"], r"data must be \[N=2, D\]"),
        ([0.0, 1.0], np.zeros((2, 2)), ["a"], "1 names for 2 columns"),
        ([0.0, 1.0], np.zeros((2, 2)), ["a", "a"], "duplicate names"),
    ],
)
def test_stream_invalid(t, data, names, match):
    with pytest.raises(ValueError, match=match):
        Stream(t, data, names)


def test_transform_and_image_validation():
    with pytest.raises(ValueError, match="quat_wxyz"):
        TransformStream([0.0], ["b"], np.zeros((1, 1, 3)), np.zeros((1, 1, 3)))
    with pytest.raises(ValueError, match="uint8"):
        ImageStream([0.0], np.zeros((1, 4, 4, 3), dtype=np.float32), "cam")
    with pytest.raises(ValueError, match="RGB"):
        ImageStream([0.0], np.zeros((1, 4, 4), dtype=np.uint8), "cam")


def test_episode_topics_and_event_order():
    meta = EpisodeMeta(task="t", seed=0)
    s = Stream([0.0], [[1.0]], ["a"])
    e = Episode(meta, events=[Event("/skills", 2.0, {}), Event("/contacts", 1.0, {})])
    assert [ev.t for ev in e.events] == [1.0, 2.0]
    assert e.events_on("/skills")[0].t == 2.0
    for bad in ("/tf", "/camera/head", "state", "/a b"):
        with pytest.raises(ValueError, match="topic"):
            Episode(meta, streams={bad: s})
    with pytest.raises(ValueError, match="both a stream and events"):
        Episode(meta, streams={"/x": s}, events=[Event("/x", 0.0, {})])
