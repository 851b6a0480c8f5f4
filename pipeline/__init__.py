"""hoiforge: the library. No CLI, no stage glue (see ``stages/``)."""

import os

# Headless by default: MuJoCo picks its GL backend at import, so this must precede it.
# Nothing is ever fetched from a model hub at run time.
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("HF_HUB_OFFLINE", "1")
