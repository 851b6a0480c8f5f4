from tests.pipeline.policy.policy_data import artifacts_with_dataset, tiny_dataset  # noqa: F401
