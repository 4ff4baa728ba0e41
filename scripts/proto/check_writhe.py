"""Item 2: Gauss writhe of the built plectoneme (half-line closure at infinity) vs W_loop + 2 m sin(alpha)."""
import sys, time, numpy as np, mpmath as mp
from loop import Loop, set_dps
from glue import find_s1
from build import built, full_curve, gauss_writhe, C2
set_dps(0)
cases = [(0.485, 'max', 1), (0.485, 'max', 2.5), (0.485, 'max', 4), (1.0, 'max', 2.5), (0.8, 'min', 1), (0.8, 'min', 2.5)]
if len(sys.argv) > 1: cases = cases[:int(sys.argv[1])]
for b, br, m in cases:
    lp = Loop(b, 0); s1 = find_s1(lp, br)
    c = float(lp.beta); s_end = (np.log(4 * c**2 / 1e-16) / 2) / c     # 1 - z < 1e-16 beyond s_end
    res = []
    for h in (0.04, 0.02):
        t0 = time.time()
        pieces, H, L2, Th, E1, d = built(lp, s1, m, s_end, h)
        P, T, W = full_curve(pieces)
        E2 = E1 * C2
        res.append(gauss_writhe(P, T, W, E1, E2, d))
    wr = (4 * res[1] - res[0]) / 3
    al = float(H['alpha']); Wl = float(lp.writhe())
    pred = Wl + 2 * m * np.sin(al)
    print(f"b={b} {br} m={m}: Wr(h=.04)={res[0]:.8f} Wr(h=.02)={res[1]:.8f} Richardson={wr:.8f} | "
          f"W_loop={Wl:.8f} 2m sin(a)={2*m*np.sin(al):.8f} W_loop+2m sin a={pred:.8f}  diff={wr-pred:.2e}  "
          f"({time.time()-t0:.0f}s)", flush=True)
