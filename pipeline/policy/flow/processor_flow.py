"""Pre/post processors of the ``flow`` policy (LeRobot's standard normalising pipeline)."""

from __future__ import annotations

from pipeline.policy.flow.configuration_flow import FlowConfig
from pipeline.policy.processors import normalizing_processors


def make_flow_pre_post_processors(config: FlowConfig, dataset_stats=None):
    """Normalise inputs and actions with the dataset's statistics; un-normalise actions."""
    return normalizing_processors(config, dataset_stats)
