"""The key-action DiT (LeRobot-style layout: ``configuration_dit`` + ``modeling_dit``)."""
