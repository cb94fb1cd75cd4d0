"""Experiments behind docs/EVALUATION.md, one module per experiment (camsync experiments NAME)."""
