#!/usr/bin/env python3
"""Generate high-precision reference values for `plectoneme::special`.

Writes ``tests/data/special_reference.csv`` (read by ``tests/special_accuracy.rs``).
Run as ``python3 scripts/gen_special_reference.py`` (Python >= 3.9, ``pip install mpmath``;
optionally ``pip install gmpy2``, which mpmath then uses as its backend: ~2x faster, same output).
The rows are computed in a process pool (ordered map, so the output does not depend on it).
Run time on 2 cores: ~3.5 min with gmpy2, ~5-6 min with mpmath's pure-Python backend, of which
~40-80 s is the self-check of the formulas (``--skip-selfcheck`` skips it, for development only).
Deterministic: all random inputs come from ``random.Random(SEED)``; the output is byte-identical
from run to run.

Columns
-------
``func,a,b,c,value,da,db,d2a,cond,cond_da,cond_db,cond_d2a``

* ``a,b,c``: the inputs in the order of the Rust call (``a.func(b, c)``); unused inputs are 0.
  Every input is generated as an IEEE double first and then evaluated exactly (``mpf(float)``),
  so the reference is the exact function value at the double that the Rust test passes.
* ``value``: f(a, b, c), rounded to the nearest double, written as Python ``repr`` (the shortest
  decimal string that round-trips to that double, at most 17 significant digits).
* ``da``, ``db``: first partial derivatives w.r.t. a and b (empty where not provided);
  ``d2a``: second partial derivative w.r.t. a (empty where not provided). For the ``*_comp``
  entry points the derivative w.r.t. the complementary parameter m1 is d/dm1 = -d/dm.
  Derivatives are filled for a random ~45 % of the rows of every function (and left empty
  where they are infinite, subnormal, or larger than 1e300 in magnitude).
* ``cond``: the relative condition number of the value w.r.t. its inputs,
  ``kappa = |a f_a / f| + |b f_b / f| + |c f_c / f|`` (partials from the analytic formulas below,
  evaluated in mpmath), always filled. ``0`` means f = 0 exactly (the test then uses an
  absolute error). ``cond_da``, ``cond_db``, ``cond_d2a``: the same quantity for the derivative
  columns (``|a g_a/g| + ...`` with g the derivative), estimated by a relative perturbation
  x_i -> x_i (1 - 1e-30) of each input in turn at full working precision (only the order of
  magnitude matters). The Rust test allows ``tol * max(1, kappa)``: an f64 algorithm is at best
  backward stable, i.e. it returns f at inputs perturbed by a few ulps (for instance K - u is
  formed with a rounded K), which near a zero of f (cn near u = K, ...) is a large *relative*
  error that no f64 algorithm can avoid.

Conventions (mpmath / Abramowitz-Stegun, parameter m = k^2)
-----------------------------------------------------------
* K(m), E(m), Pi(n|m) = int_0^{pi/2} dt / ((1 - n sin^2 t) sqrt(1 - m sin^2 t)).
* F(phi|m), E(phi|m), Pi(phi, n|m) (incomplete, any real phi, quasi-periodic continuation
  F(phi + j pi) = F(phi) + 2 j K, same for E and Pi).
* sn, cn, dn, am (u|m).
* K0(x), K1(x) modified Bessel functions of the second kind.

How the values are computed
---------------------------
Working precision is chosen per row: ``dps = 80 + ceil(-log10 m1) + 2 ceil(-log10 m)`` (only
when 0 < m < 1), i.e. >= 80 significant digits, ~380 for m1 = 1e-300, ~680 for m = 1e-300.
This (a) makes m = 1 - m1 (and m1 = 1 - m) *exact* in mpmath, (b) absorbs the cancellation of
the 1/m1 and 1/m terms in the derivative formulas.

* Elliptic integrals: Carlson's symmetric forms (DLMF 19.25.1, 19.25.5, 19.25.7, 19.25.14),
  evaluated with mpmath's ``elliprf``/``elliprd``/``elliprj`` and written so that the
  complementary parameter enters directly: Delta^2 = 1 - m sin^2 psi = cos^2 psi + m1 sin^2 psi,
  K = R_F(0, m1, 1), E = R_F(0, m1, 1) - m/3 R_D(0, m1, 1), Pi = R_F + n/3 R_J(0, m1, 1, 1 - n).
  phi is reduced as phi = j pi + psi, |psi| <= pi/2. These are checked against mpmath's own
  ``ellipk/ellipe/ellippi/ellipf`` in the self-check.
* Jacobi functions: mpmath's ``ellipfun`` (theta-function ratios) loses many digits for m near 1
  (e.g. ~40 of 60 digits of cn(K/2) at m1 = 1e-16), so it is NOT used for the values. Instead:
  the descending Landen / AGM algorithm (A&S 16.4) at the row's working precision gives
  am(u|m) for |u| <= K/2; for K/2 < |u| the quarter-period reflection (A&S 16.8)
  sn(K - v) = cn v / dn v, cn(K - v) = k' sn v / dn v, dn(K - v) = k' / dn v is used with
  v = K - |u| computed in high precision (so sn, cn, dn near u = K are accurate *relatively*),
  and dn = sqrt(cn^2 + m1 sn^2) (no cancellation). Every Jacobi row is also computed by the
  other route (direct AGM for all u) and both must agree to >= 30 digits; the self-check also
  compares against ``mpmath.ellipfun`` at a much higher precision for moderate m, and at m1 = 0
  against tanh/sech/gd.
* Bessel: mpmath ``besselk``.
* Every row is recomputed at ``dps + 25`` and must agree to 1e-30 (relative), otherwise the
  script aborts.

Derivatives (analytic identities, evaluated in mpmath)
------------------------------------------------------
* dK/dm = (E - m1 K)/(2 m m1); d2K/dm2 = (K/4 - (1 - 2m) K')/(m m1) (Legendre's ODE);
  dE/dm = (E - K)/(2m); d2E/dm2 = -(m1 E' + E/4)/(m m1). At m = 0: pi/8, 9 pi/64, -pi/8, -3 pi/64.
* dPi/dn = [E + (m-n)K/n + (n^2-m)Pi/n] / (2(m-n)(n-1)), dPi/dm = [E/(m-1) + Pi]/(2(n-m))
  (DLMF 19.4.4) and d2Pi/dn2 from differentiating dPi/dn.
* dF/dphi = 1/Delta, dE/dphi = Delta, dPi/dphi = 1/((1 - n sin^2) Delta) and their phi-derivatives;
  dF/dm = E/(2 m m1) - F/(2m) - sin cos/(2 m1 Delta), dE/dm = (E - F)/(2m),
  dPi/dn = [E + (m-n)F/n + (n^2-m)Pi/n - n Delta sin cos/(1 - n sin^2)] / (2(m-n)(n-1)),
  dPi/dm = [E/(m-1) + Pi - m sin cos/((m-1) Delta)] / (2(n-m)).
  Where these are 0/0 (m = 0, n = 0, n = m, or m1 = 0) a 4th-order central finite difference at
  the working precision is used instead (~50 correct digits); the functions are analytic there.
* Jacobi: d/du: sn' = cn dn, cn' = -sn dn, dn' = -m sn cn, am' = dn; second derivatives
  sn'' = -sn (dn^2 + m cn^2), cn'' = cn (m sn^2 - dn^2), dn'' = m dn (sn^2 - cn^2), am'' = -m sn cn.
  d/dm at fixed u: d am/dm = -dn * dF/dm(am|m) (from F(am(u|m)|m) = u), then
  dsn/dm = cn d am/dm, dcn/dm = -sn d am/dm, ddn/dm = -(sn^2 + 2 m sn cn d am/dm)/(2 dn);
  at m = 0, dF/dm = (u - sin u cos u)/4; at m1 = 0 the first-order terms of A&S 16.15.
* All formulas are checked against high-precision finite differences in ``selfcheck()``,
  which runs on every invocation.
"""

import math
import multiprocessing
import os
import random
import sys
import time

try:
    import mpmath as mp
    from mpmath import mpf
except ImportError:  # pragma: no cover
    sys.exit("mpmath is required: pip install mpmath")

SEED = 20240611
BASE_DPS = 80
VERIFY_EXTRA_DPS = 25
DERIV_FRACTION = 0.45
PERTURB = mpf(10) ** -30

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, os.pardir, "tests", "data", "special_reference.csv")

COLUMNS = ["func", "a", "b", "c", "value", "da", "db", "d2a", "cond", "cond_da", "cond_db", "cond_d2a"]


# --------------------------------------------------------------------------------------------
# precision handling
# --------------------------------------------------------------------------------------------

def row_dps(p, comp):
    """Working precision for a row whose parameter is the double p (m, or m1 when comp).

    BASE_DPS + ceil(-log10 m1) + 2 ceil(-log10 m): the m1 term makes m = 1 - m1 exact and absorbs
    the single 1/m1 cancellation of the m-derivative formulas; the m-derivative formulas cancel
    twice near m = 0 (d2K/dm2 = (K/4 - (1 - 2m) K')/(m m1) with K' itself a 0/0 form), hence 2x."""
    d = BASE_DPS
    if 0 < p < 1:
        q = 1.0 - p  # > 0 for every double p < 1; only its order of magnitude is used
        m, m1 = (q, p) if comp else (p, q)
        d += int(math.ceil(-math.log10(m1))) + 2 * int(math.ceil(-math.log10(m)))
    return d


def split_m(x, comp):
    """(m, m1) from the row's parameter x (m, or m1 when comp).

    For the double inputs of the table, the working precision (row_dps) makes the complement
    exact; for perturbed or finite-difference arguments the rounding of the complement must stay
    far below the perturbation (relative error <= 10^(-dps/2)), which the assertion checks."""
    x = mpf(x)
    tol = mpf(10) ** -(mp.mp.dps // 2)
    if comp:
        m1 = x
        m = 1 - x
        assert abs((1 - m) - m1) <= tol * abs(m1), "precision too low for m = 1 - m1"
    else:
        m = x
        m1 = 1 - x
        assert abs((1 - m1) - m) <= tol * abs(m), "precision too low for m1 = 1 - m"
    return m, m1


# --------------------------------------------------------------------------------------------
# elliptic integrals (Carlson forms, complementary parameter explicit)
# --------------------------------------------------------------------------------------------

def reduce_phi(phi):
    """phi = j*pi + psi with |psi| <= pi/2; returns (j, psi)."""
    j = int(mp.nint(phi / mp.pi))
    return j, phi - j * mp.pi


def cK(m, m1):
    return mp.elliprf(0, m1, 1)


def cE(m, m1):
    if m1 == 0:
        return mpf(1)
    return mp.elliprf(0, m1, 1) - m / 3 * mp.elliprd(0, m1, 1)


def cPi(n, m, m1):
    return mp.elliprf(0, m1, 1) + n / 3 * mp.elliprj(0, m1, 1, 1 - n)


def _trig(psi, m1):
    s = mp.sin(psi)
    c = mp.cos(psi)
    d2 = c * c + m1 * s * s  # = 1 - m sin^2 psi without cancellation
    return s, c, d2


def cF_inc(phi, m, m1):
    j, psi = reduce_phi(phi)
    s, c, d2 = _trig(psi, m1)
    v = s * mp.elliprf(c * c, d2, 1)
    if j:
        v += 2 * j * cK(m, m1)
    return v


def cE_inc(phi, m, m1):
    j, psi = reduce_phi(phi)
    s, c, d2 = _trig(psi, m1)
    v = s * mp.elliprf(c * c, d2, 1) - m / 3 * s ** 3 * mp.elliprd(c * c, d2, 1)
    if j:
        v += 2 * j * cE(m, m1)
    return v


def cPi_inc(phi, n, m, m1):
    j, psi = reduce_phi(phi)
    s, c, d2 = _trig(psi, m1)
    v = s * mp.elliprf(c * c, d2, 1) + n / 3 * s ** 3 * mp.elliprj(c * c, d2, 1, 1 - n * s * s)
    if j:
        v += 2 * j * cPi(n, m, m1)
    return v


# --------------------------------------------------------------------------------------------
# finite differences (fallback at removable singularities of the analytic formulas)
# --------------------------------------------------------------------------------------------

def _extra_digits(R):
    """Extra working digits so that a step proportional to R loses no more than for R = 1."""
    return max(0, int(-mp.log10(R)) + 1) if R < 1 else 0


def fd1(g, x, R):
    """4th-order central first derivative; R = distance scale to the nearest singularity.

    Truncation error ~ (h/R)^4 = 10^(-4 dps/5), rounding error ~ 10^(-dps) R/h = 10^(-4 dps/5)."""
    dps = mp.mp.dps
    with mp.workdps(dps + _extra_digits(R)):
        h = R * mpf(10) ** (-(dps // 5))
        r = (-g(x + 2 * h) + 8 * g(x + h) - 8 * g(x - h) + g(x - 2 * h)) / (12 * h)
    return +r


def fd2(g, x, R):
    """4th-order central second derivative, errors ~ 10^(-2 dps/3)."""
    dps = mp.mp.dps
    with mp.workdps(dps + 2 * _extra_digits(R)):
        h = R * mpf(10) ** (-(dps // 6))
        r = (-g(x + 2 * h) + 16 * g(x + h) - 30 * g(x) + 16 * g(x - h) - g(x - 2 * h)) / (12 * h * h)
    return +r


# --------------------------------------------------------------------------------------------
# Jacobi elliptic functions
# --------------------------------------------------------------------------------------------

def am_agm(u, m, m1):
    """am(u|m) by the descending Landen (AGM) recurrence, A&S 16.4; any real u, 0 <= m < 1."""
    if m == 0:
        return u
    eps = mpf(10) ** (-mp.mp.dps - 5)
    a = mpf(1)
    b = mp.sqrt(m1)
    c = mp.sqrt(m)
    A = [a]
    C = [c]
    for _ in range(200):
        if abs(c) <= eps * a:
            break
        a_new = (a + b) / 2
        b = mp.sqrt(a * b)
        c = c * c / (4 * a_new)  # = (a - b)/2 without cancellation
        a = a_new
        A.append(a)
        C.append(c)
    else:
        raise RuntimeError("AGM did not converge")
    N = len(A) - 1
    phi = mp.ldexp(A[N] * u, N)
    for k in range(N, 0, -1):
        phi = (phi + mp.asin(C[k] / A[k] * mp.sin(phi))) / 2
    return phi


def jacobi_direct(u, m, m1):
    """(sn, cn, dn, am) from the direct AGM route."""
    phi = am_agm(u, m, m1)
    s, c = mp.sin(phi), mp.cos(phi)
    return s, c, mp.sqrt(c * c + m1 * s * s), phi


def jacobi_primary(u, m, m1):
    """(sn, cn, dn, am) for |u| <= K (+ a few ulps): AGM for |u| <= K/2, reflection otherwise."""
    if m1 == 0:  # m = 1: sn = tanh, cn = dn = sech, am = gd
        return mp.tanh(u), mp.sech(u), mp.sech(u), 2 * mp.atan(mp.tanh(u / 2))
    if m == 0:
        return mp.sin(u), mp.cos(u), mpf(1), u
    K = cK(m, m1)
    au = abs(u)
    if au <= K / 2:
        return jacobi_direct(u, m, m1)
    sg = 1 if u >= 0 else -1
    v = K - au
    sv, cv, dv, _ = jacobi_direct(v, m, m1)
    kp = mp.sqrt(m1)
    sn = sg * cv / dv
    cn = kp * sv / dv
    dn = kp / dv
    return sn, cn, dn, mp.atan2(sn, cn)


def jacobi_all(u, m, m1, primary=True):
    """Values and derivatives of sn, cn, dn, am. Returns dict name -> (value, d/du, d/dm, d2/du2)."""
    sn, cn, dn, am = (jacobi_primary if primary else jacobi_direct)(u, m, m1)
    # d am / dm at fixed u
    if m == 0:
        dFdm = (u - mp.sin(u) * mp.cos(u)) / 4
        damdm = -dn * dFdm
    elif m1 == 0:
        damdm = None  # handled via A&S 16.15 below
    else:
        Ephi = cE_inc(am, m, m1)
        dFdm = Ephi / (2 * m * m1) - u / (2 * m) - sn * cn / (2 * m1 * dn)
        damdm = -dn * dFdm
    if damdm is not None:
        dsn_dm = cn * damdm
        dcn_dm = -sn * damdm
        ddn_dm = -(sn * sn + 2 * m * sn * cn * damdm) / (2 * dn)
    else:
        # A&S 16.15.1-4: first order in m1 about m = 1; d/dm = -d/dm1
        sh, ch, th, se = mp.sinh(u), mp.cosh(u), mp.tanh(u), mp.sech(u)
        w = (sh * ch - u) / 4
        dsn_dm = -(w * se * se)
        dcn_dm = w * th * se
        ddn_dm = -((sh * ch + u) / 4 * th * se)
        damdm = -(w * se)
    return {
        "sn": (sn, cn * dn, dsn_dm, -sn * (dn * dn + m * cn * cn)),
        "cn": (cn, -sn * dn, dcn_dm, cn * (m * sn * sn - dn * dn)),
        "dn": (dn, -m * sn * cn, ddn_dm, m * dn * (sn * sn - cn * cn)),
        "am": (am, dn, damdm, -m * sn * cn),
    }


# --------------------------------------------------------------------------------------------
# row evaluation: value, partials (w.r.t. a, b, c as passed), d2a
# --------------------------------------------------------------------------------------------

def _dm_to_var(d, comp):
    """d/dm -> d/d(row variable): identity for m, minus for m1."""
    if d is None:
        return None
    return -d if comp else d


def eval_row(func, a, b, c):
    """Evaluate at the current mp.dps. a, b, c are mpf. Returns (value, [pa, pb, pc], d2a)."""
    comp = func.endswith("_comp")
    base = func[:-5] if comp else func

    if base in ("ellip_k", "ellip_e"):
        m, m1 = split_m(a, comp)
        K = cK(m, m1)
        E = cE(m, m1)
        if m == 0:
            dK, d2K, dE, d2E = mp.pi / 8, 9 * mp.pi / 64, -mp.pi / 8, -3 * mp.pi / 64
        elif m1 == 0:
            dK = d2K = dE = d2E = None
        else:
            dK = (E - m1 * K) / (2 * m * m1)
            d2K = (K / 4 - (1 - 2 * m) * dK) / (m * m1)
            dE = (E - K) / (2 * m)
            d2E = -(m1 * dE + E / 4) / (m * m1)
        if base == "ellip_k":
            return K, [_dm_to_var(dK, comp), None, None], d2K
        return E, [_dm_to_var(dE, comp), None, None], d2E

    if base == "ellip_pi":
        n = a
        m, m1 = split_m(b, comp)
        P = cPi(n, m, m1)
        if n == 0 or m == 0 or n == m:
            # removable singularities of the closed forms: finite differences
            Rn = min(mpf(1), (1 - n)) / 4
            Pn = fd1(lambda x: cPi(x, m, m1), n, Rn)
            Pnn = fd2(lambda x: cPi(x, m, m1), n, Rn)
            if comp:  # d/dm1
                pb = fd1(lambda x: cPi(n, 1 - x, x), m1, min(mpf(1), m1) / 4)
            else:  # d/dm
                pb = fd1(lambda x: cPi(n, x, 1 - x), m, min(mpf(1), m1) / 4)
        else:
            K = cK(m, m1)
            E = cE(m, m1)
            num = E + (m - n) * K / n + (n * n - m) * P / n
            den = 2 * (m - n) * (n - 1)
            Pn = num / den
            dnum = -m * K / (n * n) + (1 + m / (n * n)) * P + (n - m / n) * Pn
            dden = 2 * (m - 2 * n + 1)
            Pnn = (dnum - Pn * dden) / den
            Pm = (E / (m - 1) + P) / (2 * (n - m))
            pb = _dm_to_var(Pm, comp)
        return P, [Pn, pb, None], Pnn

    if base in ("ellip_f", "ellip_e_inc"):
        phi = a
        m, m1 = split_m(b, comp)
        j, psi = reduce_phi(phi)
        s, cc, d2 = _trig(psi, m1)
        D = mp.sqrt(d2)
        F = cF_inc(phi, m, m1)
        if base == "ellip_f":
            val = F
            da = 1 / D
            d2a = m * s * cc / D ** 3
        else:
            val = cE_inc(phi, m, m1)
            da = D
            d2a = -m * s * cc / D
        if m == 0 or m1 == 0:
            g = (lambda x: cF_inc(phi, 1 - x, x)) if base == "ellip_f" else (lambda x: cE_inc(phi, 1 - x, x))
            R = min(mpf(1), cc * cc) / 4 if m1 == 0 else mpf(1) / 4
            dv = fd1(g, m1, R)  # d/dm1
            pb = dv if comp else -dv
        else:
            E = cE_inc(phi, m, m1)
            if base == "ellip_f":
                dm = E / (2 * m * m1) - F / (2 * m) - s * cc / (2 * m1 * D)
            else:
                dm = (E - F) / (2 * m)
            pb = _dm_to_var(dm, comp)
        return val, [da, pb, None], d2a

    if base == "ellip_pi_inc":
        phi, n = a, b
        m, m1 = split_m(c, comp)
        j, psi = reduce_phi(phi)
        s, cc, d2 = _trig(psi, m1)
        D = mp.sqrt(d2)
        P = cPi_inc(phi, n, m, m1)
        w = 1 - n * s * s
        da = 1 / (w * D)
        d2a = s * cc / (w * D) * (2 * n / w + m / d2)
        if n == 0 or m == 0 or n == m or m1 == 0:
            Rn = min(mpf(1), 1 - n) / 4
            pn = fd1(lambda x: cPi_inc(phi, x, m, m1), n, Rn)
            R = min(mpf(1), cc * cc) / 4 if m1 == 0 else min(mpf(1), m1) / 4
            dv = fd1(lambda x: cPi_inc(phi, n, 1 - x, x), m1, R)  # d/dm1
            pc = dv if comp else -dv
        else:
            F = cF_inc(phi, m, m1)
            E = cE_inc(phi, m, m1)
            sc = s * cc
            pn = (E + (m - n) * F / n + (n * n - m) * P / n - n * D * sc / w) / (2 * (m - n) * (n - 1))
            pm = (E / (m - 1) + P - m * sc / ((m - 1) * D)) / (2 * (n - m))
            pc = _dm_to_var(pm, comp)
        return P, [da, pn, pc], d2a

    if base.startswith("jacobi_"):
        raise RuntimeError("jacobi rows are evaluated by eval_jacobi")

    if base in ("bessel_k0", "bessel_k1"):
        x = a
        k0 = mp.besselk(0, x)
        k1 = mp.besselk(1, x)
        if base == "bessel_k0":
            return k0, [-k1, None, None], k0 + k1 / x
        return k1, [-k0 - k1 / x, None, None], k1 + k0 / x + 2 * k1 / (x * x)

    raise ValueError(func)


def eval_jacobi(u, b, comp, primary=True):
    """Dict 'sn'/'cn'/'dn'/'am' -> (value, [pu, pb, None], d2u)."""
    m, m1 = split_m(b, comp)
    out = {}
    for name, (v, du, dm, d2u) in jacobi_all(u, m, m1, primary).items():
        out[name] = (v, [du, _dm_to_var(dm, comp), None], d2u)
    return out


# --------------------------------------------------------------------------------------------
# formatting
# --------------------------------------------------------------------------------------------

def f64(x):
    """Nearest double (mpmath's float() rounds to nearest)."""
    return float(x)


def fmt_val(x):
    """repr of the nearest double; empty where that is not a normal double or exceeds 1e300 (a derivative
    that close to the overflow threshold cannot be expected from f64 arithmetic: its intermediate
    products overflow)."""
    if x is None:
        return ""
    f = f64(x)
    if math.isinf(f) or math.isnan(f) or (f != 0 and abs(f) < 2.2250738585072014e-308) or abs(f) > 1e300:
        return ""
    return repr(f)


def fmt_cond(k):
    if k is None:
        return ""
    return "%.3e" % float(k)


def rel_agree(x, y, tol):
    if x is None or y is None:
        return x is None and y is None
    if x == y:
        return True
    scale = max(abs(x), abs(y))
    return abs(x - y) <= tol * scale


# --------------------------------------------------------------------------------------------
# input generation
# --------------------------------------------------------------------------------------------

rng = random.Random(SEED)

SPECIAL_M = [0.0, 1e-300, 1e-100, 1e-30, 1e-16, 1e-8, 1e-4, 0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99,
             0.999, 0.9999999, 1 - 2.0 ** -10, 1 - 2.0 ** -20, 1 - 2.0 ** -30, 1 - 2.0 ** -40,
             1 - 2.0 ** -52]
SPECIAL_M1 = [1e-300, 1e-250, 1e-200, 1e-150, 1e-100, 1e-50, 1e-30, 1e-20, 1e-16, 1e-12, 1e-8,
              1e-6, 1e-4, 1e-2, 0.1, 0.5, 0.9, 1.0]
SPECIAL_N = [-10.0, -5.0, -2.0, -1.0, -0.5, -0.25, -0.1, 0.0, 0.3, 0.5, 0.9, 0.95]
HALF_PI = math.pi / 2
SPECIAL_PHI = [0.0, 1e-10, 0.1, math.pi / 4, 1.0, 1.5, HALF_PI - 1e-8, HALF_PI, 2.0, math.pi,
               5.0, 3 * math.pi, -0.7, -2.5]


def rand_m():
    r = rng.random()
    if r < 0.6:
        return rng.random()  # uniform in [0, 1)
    if r < 0.85:
        return 1.0 - 10.0 ** rng.uniform(-15, 0)  # close to 1
    return 10.0 ** rng.uniform(-300, 0)  # tiny


def rand_m1():
    return 10.0 ** rng.uniform(-300, 0)


def rand_n():
    r = rng.random()
    if r < 0.5:
        return rng.uniform(-2.0, -0.1)  # the range the rod uses
    return rng.uniform(-10.0, 0.95)


def rand_phi():
    r = rng.random()
    if r < 0.8:
        return rng.uniform(0, HALF_PI)
    if r < 0.95:
        return rng.uniform(HALF_PI, 3 * math.pi)
    return -rng.uniform(0, 3 * math.pi)


def m_list(k):
    out = list(SPECIAL_M)
    while len(out) < k:
        out.append(rand_m())
    return out


def m1_list(k):
    out = list(SPECIAL_M1)
    while len(out) < k:
        out.append(rand_m1())
    return out


def pairs(xs, ys, k):
    """k pairs: every special of xs with a random y, every special of ys with a random x, then random."""
    out = []
    for x in xs:
        out.append((x, rng.choice(ys)))
    for y in ys:
        out.append((rng.choice(xs), y))
    while len(out) < k:
        out.append((rng.choice(xs), rng.choice(ys)))
    return out[:k] if len(out) > k else out


def build_inputs():
    """List of (func, a, b, c) with a, b, c doubles."""
    rows = []
    # complete K, E
    for func, gen, k in (("ellip_k", m_list, 150), ("ellip_e", m_list, 150),
                         ("ellip_k_comp", m1_list, 200), ("ellip_e_comp", m1_list, 200)):
        for x in gen(k):
            rows.append((func, x, 0.0, 0.0))
    rows.append(("ellip_e", 1.0, 0.0, 0.0))  # E(1) = 1 is finite
    rows.append(("ellip_e_comp", 0.0, 0.0, 0.0))
    # complete Pi
    for func, gen in (("ellip_pi", m_list), ("ellip_pi_comp", m1_list)):
        ns = SPECIAL_N + [rand_n() for _ in range(120)]
        ps = gen(120)
        for n, mm in pairs(ns, ps, 200):
            rows.append((func, n, mm, 0.0))
    # incomplete F, E
    for func, gen in (("ellip_f", m_list), ("ellip_e_inc", m_list),
                      ("ellip_f_comp", m1_list), ("ellip_e_inc_comp", m1_list)):
        phis = SPECIAL_PHI + [rand_phi() for _ in range(150)]
        ps = gen(150)
        for phi, mm in pairs(phis, ps, 200):
            rows.append((func, phi, mm, 0.0))
        if func.endswith("_comp"):  # m1 = 0 (m = 1) is finite for |phi| < pi/2
            for phi in (0.3, 1.0, 1.5, -1.2):
                rows.append((func, phi, 0.0, 0.0))
    # incomplete Pi
    for func, gen in (("ellip_pi_inc", m_list), ("ellip_pi_inc_comp", m1_list)):
        ps = gen(120)
        ns = SPECIAL_N + [rand_n() for _ in range(100)]
        phis = SPECIAL_PHI + [rand_phi() for _ in range(100)]
        items = []
        for phi in phis:
            items.append((phi, rng.choice(ns), rng.choice(ps)))
        for n in ns:
            items.append((rand_phi(), n, rng.choice(ps)))
        for mm in ps:
            items.append((rand_phi(), rng.choice(ns), mm))
        while len(items) < 250:
            items.append((rand_phi(), rand_n(), rng.choice(ps)))
        for phi, n, mm in items[:250]:
            rows.append((func, phi, n, mm))
        if func.endswith("_comp"):
            for phi, n in ((0.3, -0.5), (1.0, -2.0), (1.5, 0.5), (-1.2, -1.0)):
                rows.append((func, phi, n, 0.0))
    # Jacobi: (u, m) points; u = t K(m) rounded to double
    special_t = [0.0, 1e-10, 1e-3, 0.25, 0.5, 0.9, 0.99, 1 - 1e-6, 1.0, -0.5, -1.0]
    for prefix, gen, k in (("jacobi", m_list, 200), ("jacobi_comp", m1_list, 250)):
        comp = prefix.endswith("_comp")
        ps = gen(110)
        pts = []
        for t in special_t:
            pts.append((t, rng.choice(ps)))
        for mm in ps:
            pts.append((rng.choice(special_t), mm))
        while len(pts) < k:
            r = rng.random()
            t = rng.random() if r < 0.85 else -rng.random()
            pts.append((t, rng.choice(ps)))
        for t, mm in pts[:k]:
            with mp.workdps(row_dps(mm, comp)):
                m, m1 = split_m(mm, comp)
                K = cK(m, m1)
                u = f64(t * K)  # t = +-1 gives the double nearest to +-K
            rows.append((prefix, u, mm, 0.0))
        if comp:  # m1 = 0: sn = tanh, cn = dn = sech, am = gd
            for u in (0.5, 2.0, 10.0, -3.0, 25.0):
                rows.append((prefix, u, 0.0, 0.0))
    # Bessel
    xs = [10.0 ** (-6 + i * (math.log10(700.0) + 6) / 99) for i in range(100)]
    xs[-1] = 700.0
    xs += [1.0, 2.0, 0.5, 2.0 ** -20, 10.0 ** rng.uniform(-6, 0)]
    while len(xs) < 150:
        xs.append(10.0 ** rng.uniform(-6, math.log10(700.0)))
    for func in ("bessel_k0", "bessel_k1"):
        for x in xs:
            rows.append((func, x, 0.0, 0.0))
    return rows


# --------------------------------------------------------------------------------------------
# evaluation of a row (with conditioning and verification)
# --------------------------------------------------------------------------------------------

JACOBI_NAMES = ("sn", "cn", "dn", "am")


def dps_for(func, a, b, c):
    if func.startswith("bessel"):
        return BASE_DPS
    if func in ("ellip_k", "ellip_e", "ellip_k_comp", "ellip_e_comp"):
        p = a
    elif func.startswith("ellip_pi_inc"):
        p = c
    else:
        p = b
    return row_dps(p, func.endswith("_comp"))


def evaluate_point(func, a, b, c):
    """Evaluate a row-group at the current precision: dict func_name -> (value, partials, d2a).

    For Jacobi one group yields the four rows sn, cn, dn, am."""
    A, B, C = mpf(a), mpf(b), mpf(c)
    if func.startswith("jacobi"):
        comp = func.endswith("_comp")
        res = eval_jacobi(A, B, comp)
        suffix = "_comp" if comp else ""
        return {"jacobi_%s%s" % (k, suffix): v for k, v in res.items()}
    return {func: eval_row(func, A, B, C)}


def perturbed(func, a, b, c, i):
    """Same as evaluate_point with input i scaled by (1 - PERTURB)."""
    ins = [mpf(a), mpf(b), mpf(c)]
    ins[i] = ins[i] * (1 - PERTURB)
    if func.startswith("jacobi"):
        comp = func.endswith("_comp")
        res = eval_jacobi(ins[0], ins[1], comp)
        suffix = "_comp" if comp else ""
        return {"jacobi_%s%s" % (k, suffix): v for k, v in res.items()}
    return {func: eval_row(func, *ins)}


def nvars(func):
    if func.startswith("bessel") or func in ("ellip_k", "ellip_e", "ellip_k_comp", "ellip_e_comp"):
        return 1
    if func.startswith("ellip_pi_inc"):
        return 3
    return 2


def compute_group(func, a, b, c, want_deriv):
    """Returns list of CSV rows (lists of strings) for this input point."""
    dps = dps_for(func, a, b, c)
    ins = [a, b, c]
    nv = nvars(func)
    with mp.workdps(dps):
        res = evaluate_point(func, a, b, c)
        pert = []
        if want_deriv:
            for i in range(nv):
                pert.append(perturbed(func, a, b, c, i) if ins[i] != 0 else None)
    with mp.workdps(dps + VERIFY_EXTRA_DPS):
        chk = evaluate_point(func, a, b, c)
        if func.startswith("jacobi"):
            # independent route: direct AGM for every u (no reflection)
            comp = func.endswith("_comp")
            if not (comp and b == 0):  # the AGM needs m < 1
                alt = eval_jacobi(mpf(a), mpf(b), comp, primary=False)
                for k, v in alt.items():
                    name = "jacobi_%s%s" % (k, "_comp" if comp else "")
                    ref = chk[name]
                    for x, y in zip([v[0]] + v[1] + [v[2]], [ref[0]] + ref[1] + [ref[2]]):
                        if not rel_agree(x, y, mpf(10) ** -30):
                            raise RuntimeError("Jacobi routes disagree at %s u=%r b=%r: %s vs %s"
                                               % (name, a, b, mp.nstr(x, 40), mp.nstr(y, 40)))
    out = []
    with mp.workdps(dps):
        for name in sorted(res.keys(), key=lambda s: JACOBI_NAMES.index(s.split("_")[1])
                           if s.startswith("jacobi") else 0):
            v, parts, d2 = res[name]
            cv, cparts, cd2 = chk[name]
            for x, y, what in zip([v] + parts + [d2], [cv] + cparts + [cd2],
                                  ["value", "pa", "pb", "pc", "d2a"]):
                if not rel_agree(x, y, mpf(10) ** -30):
                    raise RuntimeError("precision check failed for %s(%r,%r,%r) %s: %s vs %s"
                                       % (name, a, b, c, what, mp.nstr(x, 40), mp.nstr(y, 40)))
            # condition number of the value
            if v == 0:
                cond = mpf(0)
            else:
                cond = mpf(0)
                for i in range(nv):
                    if ins[i] != 0 and parts[i] is not None:
                        cond += abs(mpf(ins[i]) * parts[i] / v)
            row = [name, repr(float(a)), repr(float(b)), repr(float(c)), fmt_val(v)]
            dcols = ["", "", ""]
            dconds = ["", "", ""]
            if want_deriv:
                cols = [parts[0], parts[1] if nv >= 2 else None, d2]
                for j, g in enumerate(cols):
                    s = fmt_val(g)
                    if s == "":
                        continue
                    dcols[j] = s
                    if g == 0:
                        dconds[j] = fmt_cond(0)
                        continue
                    kap = mpf(0)
                    for i in range(nv):
                        if pert[i] is None:
                            continue
                        pv, pparts, pd2 = pert[i][name]
                        gp = [pparts[0], pparts[1] if nv >= 2 else None, pd2][j]
                        kap += abs(gp - g) / (PERTURB * abs(g))
                    dconds[j] = fmt_cond(kap)
            if row[4] == "":
                raise RuntimeError("value not representable: %s(%r,%r,%r) = %s" % (name, a, b, c, v))
            out.append(row + dcols + [fmt_cond(cond)] + dconds)
    return out


# --------------------------------------------------------------------------------------------
# self-check of the formulas and routes against independent mpmath code paths
# --------------------------------------------------------------------------------------------

def selfcheck():
    t0 = time.time()
    tol = mpf(10) ** -40
    with mp.workdps(120):
        # Carlson forms vs mpmath's Legendre functions (moderate m so mpmath's own 1 - m is harmless)
        for m in (mpf("0.3"), mpf("0.9"), mpf(0)):
            m1 = 1 - m
            assert rel_agree(cK(m, m1), mp.ellipk(m), tol)
            assert rel_agree(cE(m, m1), mp.ellipe(m), tol)
            for n in (mpf(-3), mpf("-0.4"), mpf("0.7")):
                assert rel_agree(cPi(n, m, m1), mp.ellippi(n, m), tol)
            for phi in (mpf("0.3"), mpf("1.5"), mpf(2), mpf(7), mpf(-4)):
                assert rel_agree(cF_inc(phi, m, m1), mp.ellipf(phi, m), tol)
                assert rel_agree(cE_inc(phi, m, m1), mp.ellipe(phi, m), tol)
                for n in (mpf(-3), mpf("0.7")):
                    assert rel_agree(cPi_inc(phi, n, m, m1), mp.ellippi(n, phi, m), tol), (phi, n, m)
        # defining integrals by quadrature
        m, n, phi = mpf("0.7"), mpf("-1.3"), mpf("2.2")
        m1 = 1 - m
        q = mp.quad(lambda t: 1 / ((1 - n * mp.sin(t) ** 2) * mp.sqrt(1 - m * mp.sin(t) ** 2)),
                    [0, mp.pi / 2, phi])
        assert rel_agree(q, cPi_inc(phi, n, m, m1), mpf(10) ** -30)
    # Legendre relation and the AGM form of K at m1 = 1e-300, exact parameters
    with mp.workdps(row_dps(1e-300, True)):
        m1 = mpf(1e-300)
        m = 1 - m1
        lhs = cE(m, m1) * cK(m1, m) + cE(m1, m) * cK(m, m1) - cK(m, m1) * cK(m1, m)
        assert abs(lhs - mp.pi / 2) < mpf(10) ** -100
        # AGM form of K
        assert rel_agree(cK(m, m1), mp.pi / (2 * mp.agm(1, mp.sqrt(m1))), mpf(10) ** -100)
    # analytic derivatives vs finite differences (both at high precision)
    with mp.workdps(120):
        def num(func, ins, i):
            def g(x):
                z = list(ins)
                z[i] = x
                return eval_row(func, *z)[0]
            return mp.diff(g, ins[i])

        cases = [("ellip_k", [mpf("0.3"), 0, 0]), ("ellip_e", [mpf("0.8"), 0, 0]),
                 ("ellip_k_comp", [mpf("1e-5"), 0, 0]), ("ellip_e_comp", [mpf("0.2"), 0, 0]),
                 ("ellip_pi", [mpf("-1.5"), mpf("0.6"), 0]), ("ellip_pi_comp", [mpf("0.4"), mpf("1e-3"), 0]),
                 ("ellip_pi", [mpf(0), mpf("0.6"), 0]), ("ellip_pi", [mpf("-0.5"), mpf(0), 0]),
                 ("ellip_f", [mpf("1.2"), mpf("0.7"), 0]), ("ellip_f_comp", [mpf("4.2"), mpf("1e-4"), 0]),
                 ("ellip_f", [mpf("1.2"), mpf(0), 0]), ("ellip_e_inc", [mpf("-2.0"), mpf("0.95"), 0]),
                 ("ellip_e_inc_comp", [mpf("0.6"), mpf("0.3"), 0]), ("ellip_e_inc_comp", [mpf("0.6"), mpf(0), 0]),
                 ("ellip_f_comp", [mpf("1.1"), mpf(0), 0]),
                 ("ellip_pi_inc", [mpf("1.3"), mpf("-0.8"), mpf("0.5")]),
                 ("ellip_pi_inc", [mpf("5.3"), mpf("0.6"), mpf("0.2")]),
                 ("ellip_pi_inc_comp", [mpf("0.9"), mpf("-4"), mpf("1e-3")]),
                 ("ellip_pi_inc", [mpf("0.9"), mpf(0), mpf("0.5")]),
                 ("ellip_pi_inc_comp", [mpf("0.9"), mpf("-2"), mpf(0)]),
                 ("bessel_k0", [mpf("0.7"), 0, 0]), ("bessel_k1", [mpf("13.1"), 0, 0])]
        for func, ins in cases:
            v, parts, d2 = eval_row(func, *ins)
            for i in range(nvars(func)):
                if parts[i] is None:
                    continue
                ref = num(func, ins, i)
                assert rel_agree(parts[i], ref, mpf(10) ** -30), (func, ins, i, parts[i], ref)

            def ga(x):
                z = list(ins)
                z[0] = x
                return eval_row(func, *z)[0]
            ref2 = mp.diff(ga, ins[0], 2)
            assert rel_agree(d2, ref2, mpf(10) ** -30) or abs(d2 - ref2) < mpf(10) ** -100, (func, ins, d2, ref2)
        # Jacobi: derivatives, routes, and mpmath.ellipfun (theta functions) at double precision
        for comp, b in ((False, mpf("0.7")), (False, mpf(0)), (True, mpf("1e-6")), (False, mpf("0.999"))):
            m, m1 = split_m(b, comp)
            K = cK(m, m1)
            for t in (mpf("0.1"), mpf("0.6"), mpf("0.97"), mpf(-0.8)):
                u = t * K
                r = eval_jacobi(u, b, comp)
                for name in JACOBI_NAMES:
                    v, parts, d2 = r[name]
                    fu = lambda x: eval_jacobi(x, b, comp)[name][0]
                    fb = lambda x: eval_jacobi(u, x, comp)[name][0]
                    assert rel_agree(parts[0], mp.diff(fu, u), mpf(10) ** -30)
                    assert rel_agree(d2, mp.diff(fu, u, 2), mpf(10) ** -30)
                    if b != 0:
                        assert rel_agree(parts[1], mp.diff(fb, b), mpf(10) ** -25), (name, u, b)
                    else:  # one-sided at m = 0 is not possible for the AGM; series check
                        hh = mpf(10) ** -40
                        assert rel_agree(parts[1], (fb(hh) - v) / hh, mpf(10) ** -30)
                if m > 0:
                    with mp.workdps(400):
                        mm = +m
                        for name in ("sn", "cn", "dn"):
                            ref = mp.ellipfun(name, u, m=mm)
                            assert rel_agree(r[name][0], ref, mpf(10) ** -60), (name, u, m, ref)
        # m1 = 0 limits (A&S 16.15) vs the AGM at tiny m1
        for u in (mpf("0.5"), mpf(3)):
            r0 = eval_jacobi(u, mpf(0), True)
            with mp.workdps(200):
                hh = mpf(10) ** -60
                r1 = eval_jacobi(u, hh, True)
                for name in JACOBI_NAMES:
                    assert rel_agree(r0[name][0], r1[name][0], mpf(10) ** -55)
                    assert rel_agree(r0[name][1][1], (r1[name][0] - r0[name][0]) / hh, mpf(10) ** -50), name
    # reflection vs direct AGM at tiny m1, and the exact values at u = K/2
    with mp.workdps(row_dps(1e-200, True)):
        m1 = mpf(1e-200)
        m = 1 - m1
        K = cK(m, m1)
        for u in (K * mpf("0.7"), K - mpf(10) ** -15):
            p = jacobi_primary(u, m, m1)
            d = jacobi_direct(u, m, m1)
            for x, y in zip(p, d):
                assert rel_agree(x, y, mpf(10) ** -40)
        # exact special values: sn(K/2) = 1/sqrt(1+k'), cn(K/2) = sqrt(k'/(1+k')), dn(K/2) = sqrt(k')
        kp = mp.sqrt(m1)
        s, cn, dn, _ = jacobi_primary(K / 2, m, m1)
        assert rel_agree(s, 1 / mp.sqrt(1 + kp), mpf(10) ** -60)
        assert rel_agree(cn, mp.sqrt(kp / (1 + kp)), mpf(10) ** -60)
        assert rel_agree(dn, mp.sqrt(kp), mpf(10) ** -60)
    print("self-check passed (%.1f s)" % (time.time() - t0), file=sys.stderr)


# --------------------------------------------------------------------------------------------

def _work(item):
    func, a, b, c, want = item
    return compute_group(func, a, b, c, want)


def main():
    t0 = time.time()
    if "--skip-selfcheck" not in sys.argv[1:]:
        selfcheck()
    inputs = build_inputs()
    drng = random.Random(SEED + 1)
    items = [(func, a, b, c, drng.random() < DERIV_FRACTION) for (func, a, b, c) in inputs]
    rows = []
    # The rows are independent; a process pool with an *ordered* map keeps the output deterministic.
    nproc = max(1, min(8, os.cpu_count() or 1))
    with multiprocessing.Pool(nproc) as pool:
        for k, group in enumerate(pool.imap(_work, items, chunksize=4)):
            rows.extend(group)
            if (k + 1) % 250 == 0:
                print("  %d/%d input points, %.0f s" % (k + 1, len(items), time.time() - t0), file=sys.stderr)
    # coverage report
    counts = {}
    dcount = {}
    for r in rows:
        counts[r[0]] = counts.get(r[0], 0) + 1
        if r[5] or r[6] or r[7]:
            dcount[r[0]] = dcount.get(r[0], 0) + 1
    for f in sorted(counts):
        frac = dcount.get(f, 0) / counts[f]
        print("%-20s %5d rows, %4.0f%% with derivatives" % (f, counts[f], 100 * frac), file=sys.stderr)
        assert frac >= 0.3, f
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w", newline="\n") as fh:
        fh.write(",".join(COLUMNS) + "\n")
        for r in rows:
            fh.write(",".join(r) + "\n")
    print("wrote %d rows to %s in %.0f s" % (len(rows), os.path.normpath(OUT), time.time() - t0),
          file=sys.stderr)


if __name__ == "__main__":
    main()
