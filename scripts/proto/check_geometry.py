"""Item 1: continuity of the built curve at the glue points and interwinding; handedness."""
import numpy as np, mpmath as mp
from loop import Loop, set_dps
from glue import find_s1, helix
from build import rot, C2
set_dps(0)
for b, eps, br in [(0.485, 0, 'max'), (1.0, 0, 'max'), (0.8, 0, 'min'), (0.6, 1e-3, 'max')]:
    set_dps(eps); lp = Loop(b, eps); s1 = find_s1(lp, br); H = helix(lp, s1)
    r, A, Q, B, D = (H[k] for k in ('r', 'A', 'Q', 'B', 'D'))
    P1, t1, _, _ = lp.state(s1)
    for m in (1, 2.5, 4):
        L2 = 2 * mp.pi * m / abs(A); Th = A * L2
        hel = lambda sg: [r * mp.cos(A * sg + B), Q * sg + D, r * mp.sin(A * sg + B)]
        helt = lambda sg: [-A * r * mp.sin(A * sg + B), Q, A * r * mp.cos(A * sg + B)]
        e_pos0 = max(abs(a - c) for a, c in zip(hel(0), P1))
        e_tan0 = max(abs(a - c) for a, c in zip(helt(0), t1))
        # end of helix vs rotated+translated tail start
        tailP = rot(float(Th), np.array([float(x) for x in P1])) + np.array([0, float(Q * L2), 0])
        tailT = rot(float(Th), np.array([float(x) for x in t1]))
        e_pos1 = np.max(np.abs(np.array([float(x) for x in hel(L2)]) - tailP))
        e_tan1 = np.max(np.abs(np.array([float(x) for x in helt(L2)]) - tailT))
        # strand 2 = C2 image of strand 1 at the same height: azimuth difference about the y axis
        sg = L2 * 0.37; p1 = np.array([float(x) for x in hel(sg)]); p2 = p1 * C2
        dpsi = (np.arctan2(p2[2], p2[0]) - np.arctan2(p1[2], p1[0])) % (2 * np.pi)
        print(f"b={b} eps={eps} {br} m={m}: |dP|,|dt| at +s1: {float(e_pos0):.1e} {float(e_tan0):.1e};"
              f" at helix end: {e_pos1:.1e} {e_tan1:.1e}; strand azimuth gap/pi = {dpsi/np.pi:.15f}")
    print(f"   r={float(r):.6f} A={float(A):.6f} Q={float(Q):.6f} alpha={float(H['alpha']):.6f} "
          f"tau=-AQ={float(H['tau']):.6f}  handedness: {'LEFT' if A*Q > 0 else 'RIGHT'} (x,z)-angle rises with y")
