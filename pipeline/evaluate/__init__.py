"""Closed-loop policy evaluation in MuJoCo physics (the ``evaluate`` stage; docs/evaluate.md)."""
