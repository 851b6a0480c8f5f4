"""Visuomotor policies trained by ``train_policy`` (docs/policy.md)."""
