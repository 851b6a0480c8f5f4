"""Native libraries' routine chatter, silenced at its source; their warnings and errors stay.

A stage prints its progress bar and one result line. Left alone, placo prints every model it
loads and the G1's self-collisions in the neutral pose (13 lines per controller, in every
generation worker), SVT-AV1 (LeRobot's video encoder) a 25-line banner per episode, FFmpeg
its muxer notes and Hugging Face ``datasets`` a progress bar per episode.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import re
import sys
import tempfile
from collections.abc import Callable, Iterator

# placo's model loader at every load: its banner, the self-collision listing (adjacent links'
# meshes touch in the neutral pose) and the camera_look_at notice (the G1 has no head frames).
PLACO_ROUTINE = re.compile(
    r"^(Loading model: .*"
    r"|WARNING: Robot has the following self collisions in neutral position:"
    r"|\s+-\S+ collides with \S+"
    r"|WARNING: Can't find head frames in the model, camera_look_at won't work)$"
)


def quiet_native_logs() -> None:
    """Lowers the log levels of the encoders a stage uses; call once at process start.

    Environment variables already set win (``SVT_LOG=3`` shows SVT-AV1's banner again).
    """
    os.environ.setdefault("SVT_LOG", "1")  # SVT-AV1: errors only (it reads this per encoder)
    os.environ.setdefault("HF_DATASETS_DISABLE_PROGRESS_BARS", "1")  # read when datasets loads
    try:
        import av.logging
    except ImportError:  # no video encoding in this environment
        return
    # FFmpeg's own threshold: LeRobot restores FFmpeg's default callback after each encode,
    # which prints at this level (INFO by default: "Starting second pass: moving the moov atom")
    av.logging.set_libav_level(av.logging.WARNING)


def _libc_fflush() -> None:
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None).fflush(None)


@contextlib.contextmanager
def filtered_native_output(routine: re.Pattern[str] | Callable[[str], bool]) -> Iterator[None]:
    """Captures what native code writes to file descriptors 1 and 2 inside the block; lines
    ``routine`` matches are dropped, the rest go to ``sys.stderr`` afterwards.
    """
    drop = routine.match if isinstance(routine, re.Pattern) else routine
    for stream in (sys.stdout, sys.stderr):
        stream.flush()
    saved = [os.dup(1), os.dup(2)]
    with tempfile.TemporaryFile(mode="w+b") as sink:
        try:
            os.dup2(sink.fileno(), 1)
            os.dup2(sink.fileno(), 2)
            yield
        finally:
            for stream in (sys.stdout, sys.stderr):
                stream.flush()
            _libc_fflush()  # C stdio buffers a redirected stdout: flush it into the sink
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            for fd in saved:
                os.close(fd)
            sink.seek(0)
            kept = [
                line for line in sink.read().decode(errors="replace").splitlines() if line.strip() and not drop(line)
            ]
            if kept:
                print("\n".join(kept), file=sys.stderr, flush=True)
