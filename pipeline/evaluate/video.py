"""Rollout videos: RGB frames to an H.264 MP4 (PyAV, LeRobot's own video backend)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pipeline.artifacts.atomic import atomic_path


def write_mp4(path: Path, frames: list[np.ndarray], fps: int) -> Path:
    """Writes ``frames`` (uint8 [H, W, 3], H and W even) as ``path``, atomically."""
    import av

    h, w = frames[0].shape[:2]
    with atomic_path(path) as tmp, av.open(str(tmp), "w", format="mp4") as container:
        stream = container.add_stream("libx264", rate=fps)
        stream.width, stream.height, stream.pix_fmt = w, h, "yuv420p"
        for frame in frames:
            container.mux(stream.encode(av.VideoFrame.from_ndarray(frame, format="rgb24")))
        container.mux(stream.encode())
    return Path(path)
