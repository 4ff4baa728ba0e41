"""Glued plectoneme: residual equations of the balance (eq 17, corrected) and variational (eq 25, corrected)
methods, and the zero-temperature free energy G. Dimensionless: lengths in lambda = sqrt(Kb/F), moments in
Kb/lambda, energies in F*lambda = Kb/lambda.  Unknowns x = (b, ell = ln(z3-1), s1, m, L1)."""
import mpmath as mp
from loop import Loop
from glue import tang, helix, find_s1

KB, KT = mp.mpf(205), mp.mpf(431)

def lam(F):
    return mp.sqrt(KB / F)

def parts(b, ell, s1):
    lp = Loop(b, mp.exp(ell))
    return lp, helix(lp, s1)

def r17(H, b):
    """corrected eq 17: (b - tau) sqrt(R(s1)^2 + tau^2) = 1, tau = -A Q (Frenet torsion of the helix)."""
    tau = H['tau']
    return abs(b - tau) * mp.sqrt(H['R2'] + tau**2) - 1   # |.|: eq 15 is a magnitude (mirror invariance)

def r17_printed(H, b):
    tau = H['A'] * H['Q']
    return (b - tau) * mp.sqrt(2 * b**2 * (1 - H['z']) + tau**2) - 1

def r25(H, b):
    """corrected eq 25: -(2/r) cos^3 a sin a - s_h b cos 2a ... written for general handedness:
    -(2/r) cos^3(a) sin(a) + chi * b cos(2a) + M_w sin(a) = 0, a = |alpha|,
    chi = sign(tau) (+1 right-handed, -1 left-handed), M_w = M(s1).w_hat = -sign(A) X(s1)
    (moment at the cut projected on the axis about which the strand winds positively)."""
    a = abs(H['alpha']); r = H['r']
    chi = mp.sign(H['tau']); Mw = -mp.sign(H['A']) * H['X1']
    return -2 / r * mp.cos(a)**3 * mp.sin(a) + chi * b * mp.cos(2 * a) + Mw * mp.sin(a)

def r25_printed(H, b):
    a = abs(H['alpha']); r = H['r']
    return -2 / r * mp.cos(a)**3 * mp.sin(a) + b * mp.cos(2 * a) + H['X1'] * mp.sin(a)

def L2_of(H, m):
    return 2 * mp.pi * m / abs(H['A'])          # = 2 pi m r sec(alpha)

def common(x, Lt, kt, dlk):
    """tangency, link, length, eq 18b residuals; Lt = L/lambda, kt = Kt/Kb (dimensionless)."""
    b, ell, s1, m, L1 = x
    lp, H = parts(b, ell, s1)
    rt = tang(lp, s1)
    rl = b * Lt / (2 * mp.pi * kt) + lp.writhe() + 2 * m * mp.sin(abs(H['alpha'])) - dlk
    rL = L1 + 2 * L2_of(H, m) - Lt
    r18 = lp.beta * L1 / 2 - lp.K
    return lp, H, [rt, rl, rL, r18]

def residuals(x, Lt, kt, dlk, method):
    lp, H, c = common(x, Lt, kt, dlk)
    e = r17(H, x[0]) if method == 'balance' else r25(H, x[0])
    return [c[0], e] + c[1:]

def G(x, Lt, kt):
    """zero-temperature free energy (units F lambda): loop bending + twist (whole rod) + helix bending
    - F * extension, extension = Z(L1/2) - Z(-L1/2) = L1 - delta."""
    b, ell, s1, m, L1 = x
    lp, H = parts(b, ell, s1)
    L2 = L2_of(H, m)
    a = abs(H['alpha'])
    return (lp.deficit() + (lp.h - 1) * L1 + b**2 * Lt / (2 * kt)
            + mp.cos(a)**4 / H['r']**2 * L2 - (L1 - lp.deficit()))

def initial(b, branch, Lt, kt, dlk):
    """homoclinic guess for (ell, s1, m, L1) at given b."""
    lp = Loop(b, 0); s1 = find_s1(lp, branch); H = helix(lp, s1)
    m = (dlk - b * Lt / (2 * mp.pi * kt) - lp.writhe()) / (2 * mp.sin(abs(H['alpha'])))
    L1 = Lt - 2 * L2_of(H, m)
    K = lp.beta * L1 / 2
    m1 = 16 * mp.exp(-2 * K)                    # K ~ ln(4/sqrt(m1))
    eps = m1 * lp.omz1
    return [mp.mpf(b), mp.log(eps), s1, m, L1]

def solve(Fpn, Lnm, dlk, method, b0, branch='max'):
    l = lam(Fpn); Lt = mp.mpf(Lnm) / l; kt = KT / KB
    x0 = initial(b0, branch, Lt, kt, dlk)
    mp.mp.dps = max(30, int(-x0[1] / mp.log(10)) + 30)
    x = mp.findroot(lambda *x: residuals(list(x), Lt, kt, dlk, method), x0, tol=mp.mpf(10)**(-mp.mp.dps//2), verify=False)
    x = [x[i] for i in range(5)]
    res = residuals(x, Lt, kt, dlk, method)
    return x, res, (l, Lt, kt)

def report(x, F, Lnm, dlk, scales):
    l, Lt, kt = scales
    b, ell, s1, m, L1 = x
    lp, H = parts(b, ell, s1)
    L2 = L2_of(H, m)
    return dict(F=F, L=Lnm, dLk=dlk, b=b, eps=mp.exp(ell), ln_eps=ell, s1_nm=s1 * l, m=m, L1_nm=L1 * l,
                r_nm=H['r'] * l, alpha=abs(H['alpha']), twoL2_nm=2 * L2 * l, M3=b * KB / l,
                Wloop=lp.writhe(), ext_nm=(L1 - lp.deficit()) * l, G_pNnm=G(x, Lt, kt) * KB / l,
                A=H['A'], Q=H['Q'], tau=H['tau'])

def dlk_for_fraction(Fpn, Lnm, frac, b0, branch='max'):
    """Delta Lk (rounded to 0.1) so that the balance plectoneme holds ~frac of the length (homoclinic estimate)."""
    l = lam(Fpn); Lt = mp.mpf(Lnm) / l; kt = KT / KB
    lp = Loop(b0, 0); s1 = find_s1(lp, branch); H = helix(lp, s1)
    m = frac * Lt / 2 / (2 * mp.pi / abs(H['A']))
    d = b0 * Lt / (2 * mp.pi * kt) + lp.writhe() + 2 * m * mp.sin(abs(H['alpha']))
    return mp.nint(d * 10) / 10


# ---- robust nested form: s1 is always the first (outer, 'max') tangency root, found by a 1-D solve ----
_s1_cache = {}
def s1_of(b, ell, branch='max'):
    key = (branch, mp.nstr(b, 12))
    if key not in _s1_cache:
        dps = mp.mp.dps; mp.mp.dps = 30
        _s1_cache[key] = find_s1(Loop(b, 0), branch)
        mp.mp.dps = dps
    lp = Loop(b, mp.exp(ell))
    return mp.findroot(lambda s: tang(lp, s), _s1_cache[key], tol=mp.mpf(10)**(-mp.mp.dps + 5), verify=False)

def residuals4(y, Lt, kt, dlk, method, branch='max'):
    b, ell, m, L1 = y
    s1 = s1_of(b, ell, branch)
    r = residuals([b, ell, s1, m, L1], Lt, kt, dlk, method)
    return r[1:]

def solve4(Fpn, Lnm, dlk, method, b0, branch='max'):
    l = lam(Fpn); Lt = mp.mpf(Lnm) / l; kt = KT / KB
    x0 = initial(b0, branch, Lt, kt, dlk)
    mp.mp.dps = max(30, int(-x0[1] / mp.log(10)) + 30)
    y0 = [x0[0], x0[1], x0[3], x0[4]]
    y = mp.findroot(lambda *y: residuals4(list(y), Lt, kt, dlk, method, branch), y0,
                    tol=mp.mpf(10)**(-mp.mp.dps // 2), verify=False)
    b, ell, m, L1 = (y[i] for i in range(4))
    x = [b, ell, s1_of(b, ell, branch), m, L1]
    return x, residuals(x, Lt, kt, dlk, method), (l, Lt, kt)

def solve_blocks(Fpn, Lnm, dlk, method, b0, branch='max', iters=8):
    """block iteration: (b, s1) from R1 + R2 (or R2') at fixed ell; (ell, m, L1) from R3-R5 at fixed (b, s1).
    The blocks couple only through eps = exp(ell) (< 3e-10 on the grid), so this converges in a few sweeps."""
    l = lam(Fpn); Lt = mp.mpf(Lnm) / l; kt = KT / KB
    x = initial(b0, branch, Lt, kt, dlk)
    mp.mp.dps = max(30, int(-x[1] / mp.log(10)) + 60)
    tol = mp.mpf(10)**(-mp.mp.dps + 8)
    for _ in range(iters):
        b, ell, s1, m, L1 = x
        def f2(b, s1):
            r = residuals([b, ell, s1, m, L1], Lt, kt, dlk, method); return r[:2]
        b, s1 = mp.findroot(f2, (b, s1), tol=tol, verify=False)
        def f3(ell, m, L1):
            return residuals([b, ell, s1, m, L1], Lt, kt, dlk, method)[2:]
        y = mp.findroot(f3, (ell, m, L1), tol=tol, verify=False)
        xn = [b, y[0], s1, y[1], y[2]]
        ch = max(abs(p - q) for p, q in zip(x, xn)); x = xn
        if ch < mp.mpf(10)**(-mp.mp.dps // 2): break
    return x, residuals(x, Lt, kt, dlk, method), (l, Lt, kt)
