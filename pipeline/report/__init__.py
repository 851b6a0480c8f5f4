"""The project report: tables and figures from every task's metrics files (docs/evaluate.md)."""
