#!/usr/bin/env python3
"""The accuracy of the Gauss–Legendre rules the ensemble's cut windows use (`numerics::quadrature::
gauss_legendre_for_widths`): the n = 2W + 8 point rule (rounded up to a multiple of 4) on a window W widths wide,
against mpmath's adaptive quadrature at 30 digits, for a Gaussian e^{−(t − c)²/2} on [0, W] times t^p (p = 0, 1,
3: the measure's powers of Lp near the cut), with its peak at the cut (c = 0), just inside it (0.5, 1, 2), at the
window's middle and 7.75 widths from its far end.

    pip install numpy mpmath && python3 scripts/check_gauss_legendre_widths.py

prints, per W, the rule's size and the largest relative error (docs/model.md §7 quotes it: ≤ 3e-14 up to W = 20).
With --reference it prints instead the exact integrals √(π/2)·(erf((W − c)/√2) + erf(c/√2)) for W = 4, 8, …, 20
and c = 0, 1, W/2, the reference values of `numerics::quadrature`'s test.
"""
import sys
import numpy as np
from mpmath import mp, quad, exp

mp.dps = 30

if "--reference" in sys.argv:
    from mpmath import erf, pi, sqrt

    for width in [4, 8, 12, 16, 20]:
        for c in [0, 1, width / 2]:
            value = sqrt(pi / 2) * (erf((width - c) / sqrt(2)) + erf(mp.mpf(c) / sqrt(2)))
            print(f"({width}.0, {float(c)!r}, {float(value)!r}),")
    sys.exit(0)
for width in [2, 4, 6, 8, 10, 12, 14, 16, 18, 20]:
    n = int(np.ceil(2 * width + 8))
    n = min(64, max(12, 4 * ((n + 3) // 4)))
    x, w = np.polynomial.legendre.leggauss(n)
    worst = 0.0
    for c in [0.0, 0.5, 1.0, 2.0, width / 2, max(width - 7.75, 0.0)]:
        for p in [0, 1, 3]:
            t = 0.5 * width * (x + 1.0)
            rule = 0.5 * width * np.sum(w * t**p * np.exp(-((t - c) ** 2) / 2))
            pts = [0, c, width] if 0 < c < width else [0, width]
            exact = float(quad(lambda s: s**p * exp(-((s - c) ** 2) / 2), pts))
            worst = max(worst, abs(rule / exact - 1.0))
    print(f"W = {width:2d} widths: {n:2d} points, largest relative error {worst:.1e}")
