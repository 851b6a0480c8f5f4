"""Lower-body controller: placo gait + inverse dynamics on the measured MuJoCo state.

``LocomotionController`` is imported lazily so that reading the config schema
(``pipeline.control.locomotion.config``) does not load the controller's dependencies.
"""

from __future__ import annotations

__all__ = ["LocomotionController", "LocomotionStatus"]


def __getattr__(name: str):
    if name in __all__:
        from pipeline.control.locomotion import controller

        return getattr(controller, name)
    raise AttributeError(name)
