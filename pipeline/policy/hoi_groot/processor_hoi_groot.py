"""Pre/post processors of the ``hoi_groot`` policy (LeRobot's standard normalising pipeline)."""

from __future__ import annotations

from pipeline.policy.hoi_groot.configuration_hoi_groot import HoiGrootConfig
from pipeline.policy.processors import normalizing_processors


def make_hoi_groot_pre_post_processors(config: HoiGrootConfig, dataset_stats=None):
    """Normalise inputs and actions with the dataset's statistics; un-normalise actions."""
    return normalizing_processors(config, dataset_stats)
