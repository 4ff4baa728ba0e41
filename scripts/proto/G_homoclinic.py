"""Item 5 (fast): G of the glued plectoneme in the long-rod limit (z3 - 1 = exp(ell) < 1e-9 on the whole grid,
its effect on G is O(eps*L) ~ 1e-8 relative). Reduced 1-dof G(b) + an independent scipy SLSQP minimisation over
(b, s1, m, L1) with tangency, link and length as equality constraints (eq 18b then only fixes ell)."""
import numpy as np, mpmath as mp
from scipy.optimize import minimize
from loop import Loop
from glue import tang, helix, find_s1
mp.mp.dps = 20
KB, KT = 205.0, 431.0
kt = KT / KB
_c = {}
def geo(b, s1=None):
    lp = Loop(b, 0)
    if s1 is None:
        s1 = find_s1(lp, 'max', _c.get(round(float(b), 3)))
        _c[round(float(b), 3)] = s1
    H = helix(lp, s1)
    return lp, H, s1

def Gparts(b, s1, m, L1, Lt):
    lp, H, _ = geo(b, s1)
    a = abs(float(H['alpha'])); r = float(H['r']); A = abs(float(H['A']))
    c = float(lp.beta); L2 = 2 * np.pi * m / A
    G = 4 * c + b**2 * Lt / (2 * kt) + np.cos(a)**4 / r**2 * L2 - (L1 - 4 * c)
    return G, lp, H

def reduced(b, Lt, dlk):
    lp, H, s1 = geo(b)
    a = abs(float(H['alpha'])); A = abs(float(H['A']))
    m = (dlk - b * Lt / (2 * np.pi * kt) - float(lp.writhe())) / (2 * np.sin(a))
    L1 = Lt - 4 * np.pi * m / A
    G, _, _ = Gparts(b, s1, m, L1, Lt)
    return G, m, L1, float(s1), H, lp

for F, Lnm, dlk in [(1.0, 1000, 4.5), (3.0, 1250, 8.6), (0.5, 1500, 4.7)]:
    lam = np.sqrt(KB / F); Lt = Lnm / lam
    print(f"F={F} pN L={Lnm} nm dLk={dlk}  (energies in pN nm)")
    for b in np.arange(0.30, 1.18, 0.04):
        try:
            G, m, L1, s1, H, lp = reduced(b, Lt, dlk)
        except Exception as e:
            continue
        ok = (m >= 0) and (L1 / 2 > s1)
        print(f"   b={b:.2f}  m={m:+.5f}  L1/2-s1={(L1/2-s1)*lam:+9.2f} nm  G={G*KB/lam:+.6e}  {'' if ok else 'infeasible'}")
    # SLSQP over x = (b, s1, m, L1) with equality constraints tangency, link, length and bounds m >= 0
    def cons(x):
        b, s1, m, L1 = x
        lp, H, _ = geo(b, mp.mpf(s1))
        return [float(tang(lp, mp.mpf(s1))), b * Lt / (2*np.pi*kt) + float(lp.writhe()) + 2*m*np.sin(abs(float(H['alpha']))) - dlk,
                L1 + 4*np.pi*m/abs(float(H['A'])) - Lt]
    G0, m0, L10, s10, _, _ = reduced(0.5, Lt, dlk)
    res = minimize(lambda x: Gparts(x[0], mp.mpf(x[1]), x[2], x[3], Lt)[0], [0.5, s10, m0, L10], method='SLSQP',
                   constraints=[{'type': 'eq', 'fun': cons}], bounds=[(0.3, 1.15), (0.5, 3), (0, None), (0, None)],
                   options={'ftol': 1e-14, 'maxiter': 300})
    b, s1, m, L1 = res.x
    print(f"   SLSQP: b={b:.10f} s1={s1:.6f} m={m:.3e} L1={L1:.6f} G={res.fun*KB/lam:.10e} pN nm  cons={np.max(np.abs(cons(res.x))):.1e}  ({res.message})")
    # the no-plectoneme end loop at the same dLk (m = 0): b from link b Lt/(2 pi kt) + W_loop(b) = dLk
    bl = float(mp.findroot(lambda bb: bb*Lt/(2*mp.pi*kt) + Loop(bb, 0).writhe() - dlk, 0.8))
    print(f"   pure end loop (m=0): b={bl:.10f}  G={(8*np.sqrt(1-bl**2/4) - Lt + bl**2*Lt/(2*kt))*KB/lam:.10e} pN nm")
