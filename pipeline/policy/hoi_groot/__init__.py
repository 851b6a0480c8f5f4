"""``hoi_groot``: registers ``HoiGrootConfig`` with LeRobot on import (``--policy.type=hoi_groot``)."""

from pipeline.policy.hoi_groot.configuration_hoi_groot import HoiGrootConfig

__all__ = ["HoiGrootConfig"]
