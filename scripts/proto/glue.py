"""Glued plectoneme geometry at the cut (dimensionless: lambda = Kb = F = 1)."""
import mpmath as mp
from loop import Loop, set_dps

def tang(lp, s):
    P, t, z, R2 = lp.state(s)
    return P[0] * t[0] + P[2] * t[2]

def find_s1(lp, branch, s_guess=None):
    """branch 'max': local maximum of X^2+Z^2 (first root); 'min': local minimum (second root)."""
    if s_guess is None:
        prev = None; roots = []
        s = mp.mpf('0.02')
        while s < 12:
            f = tang(lp, s)
            if prev is not None and prev * f < 0:
                roots.append(s - mp.mpf('0.01'))
            prev = f; s += mp.mpf('0.02')
        if len(roots) < 2:
            raise ValueError("no tangency root")
        s_guess = roots[0] if branch == 'max' else roots[1]
    return mp.findroot(lambda s: tang(lp, s), s_guess)

def helix(lp, s1):
    """eq 14 with signs: r, Q, A (signed), B, D, alpha, Frenet torsion tau = -A Q, M_y = X(s1), R(s1)^2."""
    P, t, z, R2 = lp.state(s1)
    X, Y, Z = P
    r = mp.sqrt(X**2 + Z**2)
    Q = t[1]
    A = (X * t[2] - Z * t[0]) / r**2          # tangent-continuity sign
    B = mp.atan2(Z, X)                          # helix phase at sigma = 0 (helix starts at the cut)
    D = Y
    alpha = mp.atan(Q / (A * r))                # signed pitch angle, tan(alpha) = Q/(A r)
    tau = -A * Q
    return dict(r=r, Q=Q, A=A, B=B, D=D, alpha=alpha, tau=tau, X1=X, Y1=Y, Z1=Z, R2=R2, z=z, s1=s1)
