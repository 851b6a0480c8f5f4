"""``flow``: registers ``FlowConfig`` with LeRobot on import (``--policy.type=flow``)."""

from pipeline.policy.flow.configuration_flow import FlowConfig

__all__ = ["FlowConfig"]
