"""Item 5: extension of the built curve along the end direction d equals the loop's Z span (any m)."""
import numpy as np, mpmath as mp
from loop import Loop, set_dps
from glue import find_s1
from build import built, C2
for b, eps in [(0.4816228973772463, 0), (0.6, 1e-3)]:
    set_dps(eps); lp = Loop(b, eps); s1 = find_s1(lp, 'max')
    s_end = 18.0 if eps == 0 else float(lp.L1) / 2
    for m in (1, 2.5, 4):
        _, H, L2, Th, E1, d = built(lp, s1, m, s_end, 0.5)
        E2 = E1 * C2
        P, _, _, _ = lp.state(mp.mpf(s_end)); Pm, _, _, _ = lp.state(mp.mpf(-s_end))
        print(f"b={b:.4f} eps={eps} m={m}: (E1-E2).d = {(E1-E2)@d:.15f}  Z(s)-Z(-s) = {float(P[2]-Pm[2]):.15f}  |E1-E2 x d| = {np.linalg.norm(np.cross(E1-E2, d)):.3f}")
