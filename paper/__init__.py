"""Reproduction of Garzó & Montanero's figures and printed numbers (scripts, not installed).

Run from the checkout: `python -m paper.campaign` (the DSMC campaign behind docs/data),
`python -m paper.figures` (docs/figures), `python -m paper.paper_numbers` (docs/paper_numbers.*).
Paths are relative to this checkout; theory numbers come from `tracerdiff`, DSMC from `dsmc`.
"""
