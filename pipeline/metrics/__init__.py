"""Reusable metrics: condition matching, contacts, deviation from ground truth, physics."""
