"""Sanity check of loop.py against direct Kirchhoff integration (t' = M x t, M = M3 e_z - P x e_z) and P' = t."""
import mpmath as mp, numpy as np
from scipy.integrate import solve_ivp
from loop import Loop, set_dps
for b, eps in [(1.2, 0.2), (1.0, 1e-3), (1.3, 0.0)]:
    set_dps(eps); lp = Loop(b, eps)
    P0, t0, _, _ = lp.state(0)
    def rhs(s, y):
        P, t = y[:3], y[3:]
        M = np.array([-P[1], P[0], b])          # M = M3 e_z - P x e_z = (-Y, X, M3)
        return np.concatenate([t, np.cross(M, t)])
    y0 = np.array([float(x) for x in P0 + t0])
    S = 6.0 if lp.homo else min(6.0, float(lp.L1) / 2)
    sol = solve_ivp(rhs, [0, S], y0, method='DOP853', rtol=1e-13, atol=1e-14, dense_output=True)
    err = 0
    for s in np.linspace(0, S, 13):
        P, t, _, _ = lp.state(s)
        err = max(err, np.max(np.abs(sol.sol(s) - np.array([float(x) for x in P + t]))))
    # symmetry P(-s) = (-X, Y, -Z)(s)
    P, _, _, _ = lp.state(1.7); Pm, _, _, _ = lp.state(-1.7)
    sym = max(abs(P[0] + Pm[0]), abs(P[1] - Pm[1]), abs(P[2] + Pm[2]))
    print(f"b={b} eps={eps}: max |closed - ODE| = {err:.2e}, symmetry {float(sym):.1e}, Wr={float(lp.writhe()):.12f}")
