"""Reproduction of Garzó & Montanero's figures and printed numbers (scripts, not installed).

Run from the checkout: `python -m paper.campaign` (the DSMC campaign behind docs/data),
`python -m paper.figures` (docs/figures), `python -m paper.paper_numbers` (docs/paper_numbers.*).
Paths are relative to this checkout; theory numbers come from `tracerdiff`, DSMC from `dsmc`.
"""
import tracerdiff as td


def ratio(*args, **kw):
    """td.diffusion_ratio as the paper plots it: the truncated expansions at every α, without
    the default SONINE_INACCURATE flag (check_accuracy=False)."""
    return td.diffusion_ratio(*args, check_accuracy=False, **kw)
