"""The search metrics of the paper (Sec. IV-B), shared by every evaluation of a search.

Rates are fractions of what a home holds that a search went through (lower is better):
R_r of its rooms, R_c of its carriers, R_i of its feature regions. The overall search
rate weighs them as the paper does.
"""

from __future__ import annotations

# OSR's weights of R_r, R_c and R_i.
OSR_WEIGHTS = (0.2, 0.3, 0.5)


def osr(r_r: float, r_c: float, r_i: float) -> float:
    """OSR = 0.2 R_r + 0.3 R_c + 0.5 R_i, in the unit of its arguments (fractions or percent)."""
    w_r, w_c, w_i = OSR_WEIGHTS
    return w_r * r_r + w_c * r_c + w_i * r_i
