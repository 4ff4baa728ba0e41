#!/usr/bin/env python3
"""Independent high-precision reference for the zero-temperature glued plectoneme's free energy G along the
WHOLE glued family (both tangency roots, through the fold), and its minimum.

Writes ``tests/data/glued_family_reference.csv`` (one row per case, at the minimum of G over the feasible
family) and ``tests/data/glued_family_scan.csv`` (G on 40 points of the feasible family per case, at the
Chebyshev-Gauss nodes of each feasible interval of s1).
Run as ``python3 scripts/gen_glued_family_reference.py`` from the repository root (Python >= 3.9,
``pip install mpmath``; no scipy). Run time: about 7 min (395 s) on one core with mpmath's pure-Python backend
(it prints its own; gmpy2, if installed, makes mpmath faster). Deterministic: no random input, the output is
identical from run to run. Development: ``python3 scripts/gen_glued_family_reference.py CASE...`` runs only the
named cases (see CASES) and writes nothing.

Model: the paper "Shape and energetics of DNA plectonemes" (§4-5, eqs 11-25) with the errata of
``docs/glued_plectoneme_derivation.md`` and ``docs/model.md`` §3. All model definitions are
imported from the mpmath prototype ``scripts/proto`` (``loop.Loop``: the end loop with eps = z3 - 1;
``glue.tang``/``glue.helix``: the cut (eq 13) and the glued helix (eq 14); ``plecto.common``: the residuals of
tangency, link, length and loop ends (eq 18b); ``plecto.G``: the free energy), nothing is re-derived here.
Dimensionless: lengths in lambda = sqrt(Kb/F), moments in Kb/lambda, energies in F*lambda; b = M3 lambda/Kb,
kt = Kt/Kb, Lt = L/lambda. Unknowns (b, ell = ln(z3 - 1), s1, m, L1):

  tangency  X X' + Z Z' = 0 at s1,
  link      b Lt/(2 pi kt) + W_loop(b, z3) + 2 m sin|alpha| = dLk,
  length    L1 + 2 L2 = Lt,  L2 = 2 pi m/|A|,
  loop ends beta L1/2 = K(m_ell),
  G = [delta + (h - 1) L1] + b^2 Lt/(2 kt) + (cos^4 alpha/r^2) L2 - (L1 - delta).

Method. The family is parametrized by the cut s1 itself: for given s1 the four constraints are solved for
(b, ell, m, L1) by Newton's method (central-difference Jacobian, Gaussian elimination with pivoting). The
tangency curve b(s1) has a maximum (the fold) where the two tangency roots merge; s1 is a regular parameter
through it (dT/db != 0 there), so the family is one smooth curve: "first root" = s1 below the case's own fold
(the outer lobe, local maximum of X^2 + Z^2 -- the only root the Rust library uses), "second root" = s1 above it.
The family is first traced from the homoclinic fold outward in both directions by continuation with a local
parameter (s1, or ell or L1 where those move much faster: near the first root's edge ell rises by ~60 while s1
moves by 0.07), until b < 0.05 (the ends b -> 0 at s1 -> 0.881, 1.915), the edge below, or the solver stops;
the scan points (fixed s1) are then solved from interpolated guesses. Working precision: 45 digits plus the
digits that m = 1 - m1 (m1 ~ eps) needs, i.e. 45 + |ell|/ln 10 + 5 (up to ~85 digits for the 1 um rod).
Feasible: m > 0 and L1 > 2 s1 + 2 (a loop of at least one lambda remains beyond each cut; the Rust library's
filter). The feasible set's boundaries are solved exactly: m = 0 (then L1 = Lt: the plain end loop, whose G does
not depend on s1, the same state on both roots) and L1 = 2 s1 + 2 ("edge"). Local minima of G on the scan are
refined by a safeguarded secant on dG/ds1 = 0 (central difference, step 1e-12). Minima at a boundary are reported
at the boundary (m = 0: the loop state; edge: the family's edge). When the minimum is the m = 0 boundary, the
row gives the first-root boundary (the second-root m = 0 point is the same physical state, printed on stdout).

link_torque_pn_nm = dG_min/d(dLk)/(2 pi) (F lambda units -> pN nm), central difference with step 1e-10 of the
re-minimized G (at m = 0: of the loop state's G), checked against the envelope value dG/d(dLk) at fixed s1.

Columns of ``glued_family_reference.csv`` (physical units: energies G F lambda in pN nm, lengths x lambda in nm,
torque M3 = b Kb/lambda in pN nm): case, force_pn, length_nm, delta_lk, root (first|second), s1_nm, b,
ln_z3_minus_1, m, loop_length_nm (L1: core + tails), plectoneme_length_nm (2 L2: rod length in both helices),
radius_nm (r), pitch_angle_rad (|alpha|), torque_pn_nm (M3), free_energy_pn_nm (G), extension_nm (L1 - delta),
link_torque_pn_nm, g_loop_state_pn_nm (G of the plain end loop at the same dLk, m = 0; empty if no loop of b < 2 holds
the link), g_straight_pn_nm (b_s^2 Lt/(2 kt) - Lt, b_s = 2 pi kt dLk/Lt; empty if b_s >= 2), min_kind (interior |
loop_state | edge | family_end). ``glued_family_scan.csv``: case, s1_nm, b, m, free_energy_pn_nm, root.
Cases: Kb = 205, Kt = 431 pN nm^2; F = 1 pN, L = 1000 nm, dLk = 4.5, 8.6, 12; F = 0.05 pN, L = 300 nm (Lt = 4.685,
far from the long-rod limit), dLk = 1.01.
"""
import csv
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, 'proto'))

import mpmath as mp  # noqa: E402
from loop import Loop  # noqa: E402
from glue import tang, helix  # noqa: E402
from plecto import common, G as G_proto, parts, L2_of, KB, KT  # noqa: E402

ROOT = os.path.dirname(HERE)
OUT_MIN = os.path.join(ROOT, 'tests', 'data', 'glued_family_reference.csv')
OUT_SCAN = os.path.join(ROOT, 'tests', 'data', 'glued_family_scan.csv')

BASE_DPS = 50          # context precision of the drivers (differences of G, secant steps)
EFF_DIGITS = 45        # digits kept beyond those m = 1 - m1 consumes
N_SCAN = 40
H_S = mp.mpf('1e-12')   # step of dG/ds1 and db/ds1
H_DLK = '1e-10'         # step of dG/ddLk


def dps_for(ell):
    return EFF_DIGITS + int(mp.ceil(max(0, -ell) / mp.log(10))) + 5


# ---------------------------------------------------------------- linear algebra / Newton
def gauss(J, r):
    n = len(r)
    A = [[J[i][j] for j in range(n)] + [r[i]] for i in range(n)]
    for j in range(n):
        p = max(range(j, n), key=lambda i: abs(A[i][j]))
        A[j], A[p] = A[p], A[j]
        if A[j][j] == 0:
            raise ZeroDivisionError('singular Jacobian')
        for i in range(j + 1, n):
            f = A[i][j] / A[j][j]
            for k in range(j, n + 1):
                A[i][k] -= f * A[j][k]
    x = [mp.mpf(0)] * n
    for i in reversed(range(n)):
        x[i] = (A[i][n] - sum(A[i][k] * x[k] for k in range(i + 1, n))) / A[i][i]
    return x


def newton(f, x0, ell_index=1, maxit=40, ell_fixed=None):
    """Newton's method with a central-difference Jacobian (step 1e-15), kept while it contracts the step by 20x
    or more per iteration (chord steps, one residual each) and recomputed otherwise. Converged when the step
    is below the attainable accuracy 10^-(EFF_DIGITS - 10), or when it stalls below 1e-25 (the prototype
    switches its pointwise loop functions to the homoclinic closed forms at m1 < 1e-28, a jump of O(1e-28)).
    Each iteration runs at dps_for(ell) digits (ell = x[ell_index], or ell_fixed when ell is not an unknown)."""
    x = [mp.mpf(v) for v in x0]
    prev = None
    J = None
    for it in range(maxit):
        ell = x[ell_index] if ell_fixed is None else ell_fixed
        if not (-600 < ell < 5):
            raise ValueError('ln(z3 - 1) out of range')
        with mp.workdps(dps_for(ell)):
            x = [+v for v in x]
            fx = f(*x)
            if any(not mp.isfinite(v) for v in fx):
                raise ValueError('non-finite residual')
            n = len(x)
            if J is None:
                h = mp.mpf('1e-15')
                J = [[None] * n for _ in range(n)]
                for j in range(n):
                    xp = list(x); xm = list(x); xp[j] += h; xm[j] -= h
                    fp, fm = f(*xp), f(*xm)
                    for i in range(n):
                        J[i][j] = (fp[i] - fm[i]) / (2 * h)
                fresh = True
            else:
                fresh = False
            dx = gauss(J, [-v for v in fx])
            x = [a + d for a, d in zip(x, dx)]
            step = max(abs(d) for d in dx)
        if step < mp.mpf(10) ** (-(EFF_DIGITS - 10)):
            return x
        if not mp.isfinite(step) or step > 1e3 or (it >= 12 and step > 1e-6):
            raise ValueError('Newton diverged')
        if prev is not None and step > prev / 20:
            if fresh and it > 4 and step < mp.mpf('1e-25'):
                return x
            J = None
        prev = step
    raise ValueError('Newton did not converge')


# ---------------------------------------------------------------- the case and its family
class Case:
    def __init__(self, name, F, Lnm, dlk):
        self.name, self.F, self.Lnm, self.dlk_str = name, F, Lnm, dlk
        self.Fm = mp.mpf(F)
        self.lam = mp.sqrt(KB / self.Fm)
        self.Lt = mp.mpf(Lnm) / self.lam
        self.kt = KT / KB
        self.dlk = mp.mpf(dlk)

    def residuals(self, b, ell, s1, m, L1, dlk=None):
        return common([b, ell, s1, m, L1], self.Lt, self.kt, self.dlk if dlk is None else dlk)[2]

    def solve(self, s1, guess, dlk=None):
        """(b, ell, m, L1) on the family at cut s1."""
        s1 = mp.mpf(s1)
        y = newton(lambda b, ell, m, L1: self.residuals(b, ell, s1, m, L1, dlk), guess)
        if not (0 < y[0] < 2):
            raise ValueError('b out of range')
        return y

    def G(self, s1, y):
        b, ell, m, L1 = y
        with mp.workdps(dps_for(ell)):
            return G_proto([b, ell, mp.mpf(s1), m, L1], self.Lt, self.kt)

    def guess_homo(self, s1, b0):
        """homoclinic start at cut s1 (as plecto.initial, but at given s1)."""
        b = mp.findroot(lambda bb: tang(Loop(bb, 0), s1), b0)
        lp = Loop(b, 0); H = helix(lp, s1)
        m = (self.dlk - b * self.Lt / (2 * mp.pi * self.kt) - lp.writhe()) / (2 * mp.sin(abs(H['alpha'])))
        L1 = self.Lt - 2 * L2_of(H, m)
        eps = 16 * mp.exp(-lp.beta * L1) * lp.omz1
        return [b, mp.log(eps), m, L1]


def fold_homoclinic():
    """fold of the homoclinic tangency curve: T = 0 and dT/ds = 0 (b maximal along the curve)."""
    with mp.workdps(45):
        def f(b, s):
            T = lambda ss: tang(Loop(b, 0), ss)
            return [T(s), mp.diff(T, s)]
        b, s = mp.findroot(f, (mp.mpf('1.1886'), mp.mpf('1.4284')), tol=mp.mpf(10) ** -40)
        ends = []
        for s0 in ('0.8814', '1.915'):
            ends.append(mp.findroot(lambda ss: tang(Loop(mp.mpf('1e-15'), 0), ss), mp.mpf(s0)))
        return +b, +s, ends


SCALE = [mp.mpf(1), mp.mpf(40), mp.mpf(1), mp.mpf(1), mp.mpf(40)]   # of u = (b, ell, s1, m, L1) in the march
STEP = mp.mpf('0.05')                                                  # largest step, in units SCALE


def solve_fixed(case, u_guess, p, dlk=None):
    """a family point with component p of u = (b, ell, s1, m, L1) fixed (p = 1, 2 or 4): Newton on the other four."""
    fixed = u_guess[p]
    free = [i for i in range(5) if i != p]

    def f(*v):
        u = [None] * 5
        for i, x in zip(free, v):
            u[i] = x
        u[p] = fixed
        return case.residuals(*u, dlk)
    if p == 1:
        v = newton(f, [u_guess[i] for i in free], ell_fixed=fixed)
    else:
        v = newton(f, [u_guess[i] for i in free], ell_index=free.index(1))
    u = [None] * 5
    for i, x in zip(free, v):
        u[i] = x
    u[p] = fixed
    if not (0 < u[0] < 2) or u[4] <= 0:
        raise ValueError('left the family')
    return u


def march(case, s_fold, b_fold):
    """points (s1, y) of the family from the homoclinic fold outward in both directions. Natural continuation
    with a local parameter (Rheinboldt): each step fixes the one of s1, ell, L1 that changed most over the last
    step (in units SCALE) and solves for the other four; near the edges L1 = 2 s1 + 2 of the first root, ell grows
    by tens while s1 moves by 1e-3, where steps in s1 alone would stall. Adaptive step (halved on failure)."""
    y0 = case.solve(s_fold, case.guess_homo(s_fold, b_fold))
    u0 = [y0[0], y0[1], mp.mpf(s_fold), y0[2], y0[3]]
    pts = {u0[2]: y0}
    for direction in (-1, 1):
        hist = [u0]
        frac = mp.mpf(1)        # step as a fraction of MAX_STEP
        while frac > mp.mpf('1e-3'):
            if len(hist) == 1:
                p, d = 2, [0, 0, direction, 0, 0]
            else:
                d = [x - y for x, y in zip(hist[-1], hist[-2])]
                p = max((1, 4), key=lambda i: abs(d[i]) / SCALE[i])
                if abs(d[p]) / SCALE[p] < 2 * abs(d[2]):
                    p = 2      # s1 unless another parameter moves twice as fast (hysteresis at turning points)
            dp = STEP * SCALE[p] * frac * (1 if d[p] > 0 else -1)
            guess = [x + dx * dp / d[p] for x, dx in zip(hist[-1], d)] if len(hist) > 1 else \
                [hist[-1][i] + (dp if i == 2 else 0) for i in range(5)]
            if not (mp.mpf('0.3') < guess[2] < mp.mpf('2.6')):
                break
            try:
                u = solve_fixed(case, guess, p)
                ok = direction * (u[2] - hist[-1][2]) > 0 and abs(u[2] - hist[-1][2]) <= mp.mpf('0.06') and \
                    abs(u[0] - hist[-1][0]) < mp.mpf('0.1')
            except (ValueError, ZeroDivisionError):
                ok = False
            if not ok:
                frac /= 2
                continue
            hist.append(u); pts[u[2]] = [u[0], u[1], u[3], u[4]]
            frac = min(mp.mpf(1), frac * 2)
            s, L1, sp, L1p = u[2], u[4], hist[-2][2], hist[-2][4]
            if u[0] < mp.mpf('0.05'):
                break   # the family's end b -> 0 (G grows without bound there)
            if (L1p > 2 * sp + 2 and L1 < 2 * s + 2) or L1 < 2 * s:
                break   # crossed the edge L1 = 2 s1 + 2 outward (beyond it the loop shrinks to nothing)
    return sorted(pts.items(), key=lambda p: p[0])


def interp_guess(pts, s):
    """piecewise-linear interpolation of y between march points (extrapolation at the ends)."""
    ss = [p[0] for p in pts]
    i = max(1, min(len(ss) - 1, next((k for k in range(len(ss)) if ss[k] >= s), len(ss) - 1)))
    (sa, ya), (sb, yb) = pts[i - 1], pts[i]
    t = (s - sa) / (sb - sa)
    return [va + t * (vb - va) for va, vb in zip(ya, yb)]


def solve_m0(case, pa, pb, dlk=None):
    """the family's m = 0 point between march points pa, pb: unknowns (b, ell, s1, L1)."""
    (sa, ya), (sb, yb) = pa, pb
    t = ya[2] / (ya[2] - yb[2])
    g = [va + t * (vb - va) for va, vb in zip(ya, yb)]
    s0 = sa + t * (sb - sa)
    f = lambda b, ell, s1, L1: case.residuals(b, ell, s1, 0, L1, dlk)
    b, ell, s1, L1 = newton(f, [g[0], g[1], s0, g[3]])
    return s1, [b, ell, mp.mpf(0), L1]


def solve_edge(case, pa, pb, dlk=None):
    """the family's edge L1 = 2 s1 + 2 between march points: unknowns (b, ell, s1, m, L1)."""
    (sa, ya), (sb, yb) = pa, pb
    ea, eb = ya[3] - 2 * sa - 2, yb[3] - 2 * sb - 2
    t = ea / (ea - eb)
    g = [va + t * (vb - va) for va, vb in zip(ya, yb)]
    s0 = sa + t * (sb - sa)
    f = lambda b, ell, s1, m, L1: case.residuals(b, ell, s1, m, L1, dlk) + [L1 - 2 * s1 - 2]
    b, ell, s1, m, L1 = newton(f, [g[0], g[1], s0, g[2], g[3]])
    return s1, [b, ell, m, L1]


def loop_state(case, dlk=None, b_guess=None):
    """the plain end loop (m = 0, L1 = Lt) holding dLk: (b, ell, G) or None if no loop with b < 2 holds it.
    Roots of the link are bracketed on a grid of b (step 0.02, ell(b) from the loop-end condition at each b);
    of several, the lowest G. b_guess: skip the grid, polish from there."""
    dlk = case.dlk if dlk is None else dlk
    Lt, kt = case.Lt, case.kt

    def f(b, ell):
        lp = Loop(b, mp.exp(ell))
        return [b * Lt / (2 * mp.pi * kt) + lp.writhe() - dlk, lp.beta * Lt / 2 - lp.K]

    def ell_est(b):  # long-loop estimate K ~ ln(4/sqrt(m1))
        lp = Loop(b, 0)
        return mp.log(16 * mp.exp(-lp.beta * Lt) * lp.omz1)

    def G_of(b, ell):
        with mp.workdps(dps_for(ell)):
            lp = Loop(b, mp.exp(ell))
            return +(lp.deficit() + (lp.h - 1) * Lt + b ** 2 * Lt / (2 * kt) - (Lt - lp.deficit()))

    starts = []
    if b_guess is not None:
        starts = [(b_guess, ell_est(b_guess))]
    else:
        prev = None
        for k in range(1, 100):
            b = mp.mpf(k) / 50
            ell = ell_est(b) if prev is None else prev[1]
            try:
                with mp.workdps(dps_for(ell)):
                    ell = mp.findroot(lambda e: f(b, e)[1], ell)
                    r = f(b, ell)[0]
            except (ValueError, ZeroDivisionError):
                prev = None
                continue
            if prev is not None and prev[2] * r <= 0:
                t = prev[2] / (prev[2] - r)
                starts.append((prev[0] + t * (b - prev[0]), prev[1] + t * (ell - prev[1])))
            prev = (b, ell, r)
    sols = []
    for b0, e0 in starts:
        try:
            b, ell = newton(f, [b0, e0])
        except (ValueError, ZeroDivisionError):
            continue
        if 0 < b < 2:
            sols.append((b, ell, G_of(b, ell)))
    return min(sols, key=lambda t: t[2]) if sols else None


def secant_root(fn, a, c, tol=mp.mpf('1e-22'), maxit=60):
    """root of fn in the bracket [a, c] (fn(a) fn(c) < 0): secant steps, bisection when they leave the
    bracket or stall (Illinois-free safeguard)."""
    fa, fc = fn(a), fn(c)
    if fa * fc > 0:
        raise ValueError('no sign change')
    x0, f0, x1, f1 = a, fa, c, fc
    for _ in range(maxit):
        x = x1 - f1 * (x1 - x0) / (f1 - f0)
        lo, hi = min(a, c), max(a, c)
        if not (lo < x < hi) or abs(x - x1) > (hi - lo) / 2:
            x = (a + c) / 2
        fx = fn(x)
        if fa * fx <= 0:
            c, fc = x, fx
        else:
            a, fa = x, fx
        x0, f0, x1, f1 = x1, f1, x, fx
        if abs(c - a) < tol or abs(x1 - x0) < tol:
            return x
    raise ValueError('secant did not converge')


class Family:
    """the family of one case at one dLk with a cache of solutions for warm starts."""

    def __init__(self, case, pts, dlk=None):
        self.case, self.dlk = case, (case.dlk if dlk is None else dlk)
        self.known = dict(pts)

    def add(self, s, y):
        self.known[mp.mpf(s)] = y

    def y(self, s):
        s = mp.mpf(s)
        if s in self.known:
            return self.known[s]
        near = min(self.known, key=lambda k: abs(k - s))
        if abs(near - s) < mp.mpf('1e-6') or len(self.known) < 2:
            guess = self.known[near]
        else:
            guess = interp_guess(sorted(self.known.items(), key=lambda p: p[0]), s)
        try:
            y = self.case.solve(s, guess, self.dlk)
        except (ValueError, ZeroDivisionError):
            y = self.walk(near, s)
        self.known[s] = y
        return y

    def walk(self, s0, s, n=16):
        """continuation from the known point s0 to s in n steps (linear extrapolation); where the direct solve
        from an interpolated guess fails (near an edge, where ell changes by tens within 1e-3 in s1)."""
        hist = [(s0, self.known[s0])]
        for k in range(1, n + 1):
            sk = s0 + (s - s0) * k / n
            if len(hist) >= 2:
                (sa, ya), (sb, yb) = hist[-2], hist[-1]
                t = (sk - sb) / (sb - sa)
                g = [vb + t * (vb - va) for va, vb in zip(ya, yb)]
            else:
                g = hist[-1][1]
            hist.append((sk, self.case.solve(sk, g, self.dlk)))
        return hist[-1][1]

    def G(self, s):
        return self.case.G(s, self.y(s))

    def dG(self, s):
        return (self.G(s + H_S) - self.G(s - H_S)) / (2 * H_S)

    def db(self, s):
        return (self.y(s + H_S)[0] - self.y(s - H_S)[0]) / (2 * H_S)


def row_quantities(case, s1, y):
    b, ell, m, L1 = y
    with mp.workdps(dps_for(ell)):
        lp, H = parts(b, ell, mp.mpf(s1))
        L2 = L2_of(H, m)
        lam = case.lam
        return dict(s1_nm=s1 * lam, b=b, ell=ell, m=m, L1_nm=L1 * lam, twoL2_nm=2 * L2 * lam,
                    r_nm=H['r'] * lam, alpha=abs(H['alpha']), M3=b * KB / lam,
                    G=case.G(s1, y) * KB / lam, ext_nm=(L1 - lp.deficit()) * lam)


def run_case(case, s_fold_h, b_fold_h, log):
    t0 = time.time()
    pts = march(case, s_fold_h, b_fold_h)
    fam = Family(case, pts)
    log(f"  march: {len(pts)} points, s1 in [{mp.nstr(pts[0][0], 6)} (b = {mp.nstr(pts[0][1][0], 4)}), "
        f"{mp.nstr(pts[-1][0], 6)} (b = {mp.nstr(pts[-1][1][0], 4)})] "
        f"({time.time() - t0:.0f} s)")
    # the case's own fold: max of b(s1)
    i = max(range(len(pts)), key=lambda k: pts[k][1][0])
    s_fold = secant_root(fam.db, pts[max(i - 1, 0)][0], pts[min(i + 1, len(pts) - 1)][0], tol=mp.mpf('1e-20'))
    b_fold = fam.y(s_fold)[0]
    log(f"  fold of this family: s1* = {mp.nstr(s_fold, 16)}, b* = {mp.nstr(b_fold, 16)}")
    root = lambda s: 'first' if s < s_fold else 'second'
    # feasible intervals
    on_edge = lambda s, y: abs(y[3] - 2 * s - 2) < mp.mpf('1e-30')
    feas = lambda s, y: y[2] > 0 and (y[3] > 2 * s + 2 or on_edge(s, y))
    intervals = []   # [(s_lo, kind_lo, y_lo, s_hi, kind_hi, y_hi)]
    cur = None
    for k, (s, y) in enumerate(pts):
        f_now = feas(s, y)
        if k == 0:
            if f_now:
                cur = [s, 'edge' if on_edge(s, y) else 'family_end', y]
            continue
        sp, yp = pts[k - 1]
        f_prev = feas(sp, yp)
        if f_now != f_prev:
            if (yp[2] > 0) != (y[2] > 0):
                sb, yb = solve_m0(case, (sp, yp), (s, y)); kind = 'loop_state'
            else:
                sb, yb = solve_edge(case, (sp, yp), (s, y)); kind = 'edge'
            fam.add(sb, yb)
            if f_now:
                cur = [sb, kind, yb]
            else:
                intervals.append(tuple(cur) + (sb, kind, yb)); cur = None
    if cur is not None:
        intervals.append(tuple(cur) + (pts[-1][0], 'edge' if on_edge(*pts[-1]) else 'family_end', pts[-1][1]))
    if not intervals:
        raise RuntimeError(f'{case.name}: no feasible glued configuration')
    for iv in intervals:
        log(f"  feasible: s1 in [{mp.nstr(iv[0], 12)} ({iv[1]}), {mp.nstr(iv[3], 12)} ({iv[4]})] "
            f"roots {root(iv[0])}..{root(iv[3])}")
    # scan: N_SCAN points in total, shared by length; in each interval the Chebyshev-Gauss nodes (all inside,
    # denser towards the ends, where boundary minima sit: the first node is ~1e-3 of the interval from its end)
    total = sum(iv[3] - iv[0] for iv in intervals)
    scan = []
    for iv in intervals:
        n = max(3, int(mp.nint(N_SCAN * (iv[3] - iv[0]) / total)))
        for k in range(n):
            s = iv[0] + (iv[3] - iv[0]) * (1 - mp.cos((2 * k + 1) * mp.pi / (2 * n))) / 2
            y = fam.y(s)
            scan.append((s, y, case.G(s, y)))
    log(f"  scan: {len(scan)} points ({time.time() - t0:.0f} s)")
    # local minima: per interval, boundary points + scan points
    cands = []
    for iv in intervals:
        seq = [(iv[0], iv[2], case.G(iv[0], iv[2]), iv[1])]
        seq += [(s, y, g, 'scan') for (s, y, g) in scan if iv[0] < s < iv[3]]
        seq += [(iv[3], iv[5], case.G(iv[3], iv[5]), iv[4])]
        for k in range(len(seq)):
            gl = seq[k - 1][2] if k > 0 else None
            gr = seq[k + 1][2] if k + 1 < len(seq) else None
            if (gl is None or seq[k][2] < gl) and (gr is None or seq[k][2] < gr):
                if seq[k][3] == 'scan':
                    s_min = secant_root(fam.dG, seq[k - 1][0], seq[k + 1][0])
                    y = fam.y(s_min)
                    cands.append(('interior', s_min, y, case.G(s_min, y)))
                else:
                    cands.append((seq[k][3], seq[k][0], seq[k][1], seq[k][2]))
    for c in cands:
        log(f"  local minimum ({c[0]}, {root(c[1])} root): s1 = {mp.nstr(c[1], 16)}, b = {mp.nstr(c[2][0], 16)}, "
            f"m = {mp.nstr(c[2][2], 12)}, G = {mp.nstr(c[3] * KB / case.lam, 16)} pN nm")
    gmin = min(c[3] for c in cands)
    best = [c for c in cands if c[3] - gmin < mp.mpf('1e-20')]
    best.sort(key=lambda c: (root(c[1]) != 'first', c[1]))   # m = 0 on both roots: the same state
    kind, s1, y, g = best[0]
    # link torque
    hd = mp.mpf(H_DLK)
    if kind == 'interior':
        d2 = (fam.G(s1 + mp.mpf('1e-6')) - 2 * g + fam.G(s1 - mp.mpf('1e-6'))) / mp.mpf('1e-12')
        gs = []
        for sg in (1, -1):
            fd = Family(case, [(s1, case.solve(s1, y, case.dlk + sg * hd))], case.dlk + sg * hd)
            sm = secant_root(fd.dG, s1 - mp.mpf('1e-7'), s1 + mp.mpf('1e-7'))
            gs.append(fd.G(sm))
        env = [case.G(s1, case.solve(s1, y, case.dlk + sg * hd)) for sg in (1, -1)]
        dG = (gs[0] - gs[1]) / (2 * hd)
        dG_env = (env[0] - env[1]) / (2 * hd)
        log(f"  d2G/ds1^2 = {mp.nstr(d2 * KB / case.lam, 8)} pN nm/lambda^2, dG/ds1 = "
            f"{mp.nstr(fam.dG(s1), 3)}; envelope dG/ddLk - re-minimized = {mp.nstr((dG_env - dG) * KB / case.lam, 3)}")
    elif kind == 'loop_state':
        gs = [loop_state(case, case.dlk + sg * hd, y[0])[2] for sg in (1, -1)]
        dG = (gs[0] - gs[1]) / (2 * hd)
    elif kind == 'edge':   # the minimum stays on the edge L1 = 2 s1 + 2
        gs = []
        for sg in (1, -1):
            f = lambda b, ell, s, m, L1, sg=sg: case.residuals(b, ell, s, m, L1, case.dlk + sg * hd) + [L1 - 2 * s - 2]
            b_, ell_, s_, m_, L1_ = newton(f, [y[0], y[1], s1, y[2], y[3]])
            gs.append(case.G(s_, [b_, ell_, m_, L1_]))
        dG = (gs[0] - gs[1]) / (2 * hd)
    else:                  # 'family_end': the last traced point, not a stationary point of anything
        dG = None
    link_torque = dG / (2 * mp.pi) * KB / case.lam if dG is not None else None
    ls = loop_state(case)
    g_loop = ls[2] * KB / case.lam if ls is not None else None
    bs = 2 * mp.pi * case.kt * case.dlk / case.Lt
    g_str = (bs ** 2 * case.Lt / (2 * case.kt) - case.Lt) * KB / case.lam if bs < 2 else None
    q = row_quantities(case, s1, y)
    log(f"  minimum: {kind}, {root(s1)} root; link torque {mp.nstr(link_torque, 16) if dG is not None else '-'} vs M3 "
        f"{mp.nstr(q['M3'], 16)} pN nm; G_loop = {mp.nstr(g_loop, 16) if g_loop is not None else '-'}, "
        f"G_straight = {mp.nstr(g_str, 16) if g_str is not None else '- (b_s >= 2)'} ({time.time() - t0:.0f} s)")
    if ls is not None:
        log(f"  loop state: b = {mp.nstr(ls[0], 16)}, ln(z3-1) = {mp.nstr(ls[1], 12)}"
            + (f"; G(family at m = 0) - G_loop = {mp.nstr(g - ls[2], 3)} F lambda, b - b_loop = "
               f"{mp.nstr(y[0] - ls[0], 3)}" if kind == 'loop_state' else ''))
    row = dict(case=case.name, force_pn=case.F, length_nm=case.Lnm, delta_lk=case.dlk_str, root=root(s1),
               s1_nm=q['s1_nm'], b=q['b'], ln_z3_minus_1=q['ell'], m=q['m'], loop_length_nm=q['L1_nm'],
               plectoneme_length_nm=q['twoL2_nm'], radius_nm=q['r_nm'], pitch_angle_rad=q['alpha'],
               torque_pn_nm=q['M3'], free_energy_pn_nm=q['G'], extension_nm=q['ext_nm'],
               link_torque_pn_nm=link_torque, min_kind=kind, g_loop_state_pn_nm=g_loop, g_straight_pn_nm=g_str)
    scan_rows = [dict(case=case.name, root=root(s), s1_nm=s * case.lam, b=y[0], m=y[2],
                      free_energy_pn_nm=g * KB / case.lam) for (s, y, g) in scan]
    return row, scan_rows, (s_fold, b_fold)


COLS = ['case', 'force_pn', 'length_nm', 'delta_lk', 'root', 's1_nm', 'b', 'ln_z3_minus_1', 'm', 'loop_length_nm',
        'plectoneme_length_nm', 'radius_nm', 'pitch_angle_rad', 'torque_pn_nm', 'free_energy_pn_nm', 'extension_nm',
        'link_torque_pn_nm', 'g_loop_state_pn_nm', 'g_straight_pn_nm', 'min_kind']
SCAN_COLS = ['case', 's1_nm', 'b', 'm', 'free_energy_pn_nm', 'root']

CASES = [('F1_L1000_dLk4.5', '1', '1000', '4.5'), ('F1_L1000_dLk8.6', '1', '1000', '8.6'),
         ('F1_L1000_dLk12', '1', '1000', '12'), ('F0.05_L300_dLk1.01', '0.05', '300', '1.01')]


def fmt(v):
    if v is None:
        return ''
    if isinstance(v, str):
        return v
    return mp.nstr(v, 20, min_fixed=-4, max_fixed=8)


def main():
    t_start = time.time()
    mp.mp.dps = BASE_DPS
    log = lambda s: print(s, flush=True)
    b_f, s_f, ends = fold_homoclinic()
    log(f"homoclinic tangency curve: fold s1* = {mp.nstr(s_f, 20)}, b* = {mp.nstr(b_f, 20)}; "
        f"ends (b -> 0) s1 = {mp.nstr(ends[0], 15)}, {mp.nstr(ends[1], 15)}")
    only = sys.argv[1:]   # development: case names to run; nothing is written then
    rows, scans = [], []
    for name, F, Lnm, dlk in CASES:
        if only and name not in only:
            continue
        case = Case(name, F, Lnm, dlk)
        log(f"{name}: F = {F} pN, L = {Lnm} nm, dLk = {dlk}, lambda = {mp.nstr(case.lam, 10)} nm, "
            f"Lt = {mp.nstr(case.Lt, 10)}")
        row, scan_rows, _ = run_case(case, s_f, b_f, log)
        rows.append(row); scans += scan_rows
    if only:
        log(f"(only {only}: nothing written) total {time.time() - t_start:.0f} s")
        return
    for path, cols, data in ((OUT_MIN, COLS, rows), (OUT_SCAN, SCAN_COLS, scans)):
        tmp = path + '.tmp'
        with open(tmp, 'w', newline='') as fh:
            w = csv.writer(fh, lineterminator='\n')
            w.writerow(cols)
            for r in data:
                w.writerow([fmt(r[c]) for c in cols])
        os.replace(tmp, path)
    log(f"wrote {OUT_MIN} and {OUT_SCAN}; total {time.time() - t_start:.0f} s")


if __name__ == '__main__':
    main()
