"""The generation fixtures (a task's smoke source demo and annotation) for the evaluation tests."""

from tests.pipeline.generate.conftest import annotated_root  # noqa: F401
