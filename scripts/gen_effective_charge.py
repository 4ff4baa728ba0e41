#!/usr/bin/env python3
"""Effective linear charge density nu(c) of DNA from the nonlinear Poisson-Boltzmann equation.

Writes ``tests/data/effective_charge.csv`` (the table embedded in
``src/model/effective_charge.rs``) and ``tests/data/effective_charge_check.csv`` (off-node check
values, read by ``tests/effective_charge.rs``). ``--rust`` also prints the table as the Rust
``const`` array that ``src/model/effective_charge.rs`` embeds (paste it there after regenerating).

Run as ``python3 scripts/gen_effective_charge.py [--rust]`` (Python >= 3.9, numpy, scipy;
``pip install numpy scipy``). Deterministic (no random input, fixed step counts and iteration
counts: two runs give byte-identical files); ~80 s on one core.

Model (Stigter 1975/1977, as used by Marko & Siggia, PRE 52, 2912 (1995))
--------------------------------------------------------------------------
DNA is an impenetrable cylinder of radius a = 1.0 nm carrying the bare line charge
nu0 = 2 e / 0.34 nm (two phosphates per base pair), in a 1:1 salt of concentration c, at
T = 298.15 K. The reduced potential psi = e phi / kT (positive-charge convention; the sign of the
DNA charge does not matter) obeys the cylindrical nonlinear Poisson-Boltzmann equation

    (1/rho) d/drho (rho dpsi/drho) = kappa^2 sinh psi,      rho > a,
    dpsi/drho (a) = -2 l_B nu0 / a                          (Gauss: field of nu0 at the surface),
    psi -> 0 as rho -> infinity,

with l_B the Bjerrum length and kappa = 1/lambda_D. In x = kappa rho the equation is
psi'' + psi'/x = sinh psi, psi'(x_a) = -2 xi / x_a, with x_a = kappa a and xi = l_B nu0 (the Manning
parameter, 4.2103 at 25 C).

Far field and the two conventions for the effective charge
----------------------------------------------------------
For x -> infinity, psi is small and obeys the linear (Debye-Hueckel) equation, so
psi(rho) -> A K0(kappa rho). The amplitude A defines the effective charge:

* LINE-CHARGE convention (the one tabulated, ``nu_per_nm``): the DH potential of a bare LINE charge
  nu is 2 l_B nu K0(kappa rho), so

      nu_eff = A / (2 l_B).

  This is the nu of the Marko-Siggia interaction U/L = kT l_B nu^2 K0(d/lambda_D) (two parallel
  line charges in DH theory); it exceeds nu0 at high salt, because a line charge of density nu_eff
  must make up for the finite size of the real cylinder.
* DH-CYLINDER convention (reported, not tabulated): the DH potential outside a cylinder of radius a
  with charge nu' is 2 l_B nu' K0(kappa rho) / (kappa a K1(kappa a)), so

      nu' = nu_eff * kappa a K1(kappa a),

  which tends to nu0 in the linear limit (nu0 -> 0).

Numerics
--------
* Inward shooting from the far field. At x_X = x_a + L (L = 30 Debye lengths) psi = A K0(x_X) is
  ~1e-13 or smaller, so the neglected nonlinear term (relative size ~psi^2/8) is < 1e-26. Inward
  integration is stable: the wanted solution grows inward (K0-like), the spurious one (I0-like)
  decays inward.
* Independent variable s = ln x + x (so that steps are logarithmic near the surface, where the
  solution varies on the scale of x, and uniform in x far out, where it varies on the scale 1),
  with x(s) = W(e^s) (Lambert W). In s, with p = x dpsi/dx:
      dpsi/ds = p / (1 + x),     dp/ds = x^2 sinh(psi) / (1 + x).
* Classical 4th-order Runge-Kutta with N equal steps in s, vectorized over all salts; the
  sensitivities d(psi, p)/d(ln A) are integrated alongside (variational equation) for Newton's
  method on ln A for the surface condition p(x_a) = -2 xi. A bisection in ln A on a coarse grid
  gives the starting point (psi blows up, or p changes sign, when A is too large).
* Convergence: N = 4000, 8000, 16000 (doubling resolution); Richardson extrapolation of the last
  two (RK4: error ~ N^-4), nu = nu_16000 + (nu_16000 - nu_8000)/15. The error estimate of the
  tabulated value is the difference between the (4000, 8000) and (8000, 16000) extrapolants plus
  the domain-doubling difference (L = 30 vs L = 60; the latter extrapolated from N = 8000, 16000,
  i.e. about the same step in s as N = 4000, 8000 at L = 30).
* Cross-check by an independent method: scipy's adaptive DOP853 (rtol 1e-13) in t = ln x with
  Brent's method on ln A, at a few salts.
* Self-check: in the linear limit nu0 -> 0 the DH-cylinder charge nu' must equal nu0.

Physical constants and formulas are those of ``src/params.rs`` (CODATA 2018; Malmberg-Maryott
permittivity; l_B = e^2/(4 pi eps0 eps_r kT); lambda_D = sqrt(eps0 eps_r kT / (2 N_A e^2 1000 c))),
written in the same operation order.
"""

import math
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from scipy.special import k0, k1, lambertw

ROOT = Path(__file__).resolve().parent.parent

# --- constants and formulas of src/params.rs ---------------------------------------------------
BOLTZMANN_J_PER_K = 1.380649e-23
ELEMENTARY_CHARGE_C = 1.602176634e-19
AVOGADRO_PER_MOL = 6.02214076e23
VACUUM_PERMITTIVITY_F_PER_M = 8.8541878128e-12
ZERO_CELSIUS_K = 273.15


def water_relative_permittivity(temperature_k):
    t = temperature_k - ZERO_CELSIUS_K
    return 87.740 + t * (-0.40008 + t * (9.398e-4 + t * (-1.410e-6)))


def bjerrum_length_nm(temperature_k):
    kt_j = BOLTZMANN_J_PER_K * temperature_k
    eps = VACUUM_PERMITTIVITY_F_PER_M * water_relative_permittivity(temperature_k)
    e2 = ELEMENTARY_CHARGE_C * ELEMENTARY_CHARGE_C
    return e2 / (4.0 * math.pi * eps * kt_j) * 1e9


def debye_length_nm(salt_molar, temperature_k):
    kt_j = BOLTZMANN_J_PER_K * temperature_k
    eps = VACUUM_PERMITTIVITY_F_PER_M * water_relative_permittivity(temperature_k)
    e2 = ELEMENTARY_CHARGE_C * ELEMENTARY_CHARGE_C
    ions_per_m3 = AVOGADRO_PER_MOL * 1000.0 * salt_molar
    return np.sqrt(eps * kt_j / (2.0 * e2 * ions_per_m3)) * 1e9


# --- the model ---------------------------------------------------------------------------------
TEMPERATURE_K = 298.15
RADIUS_NM = 1.0
BARE_CHARGE_PER_NM = 2.0 / 0.34
L_B = bjerrum_length_nm(TEMPERATURE_K)

# Table grid: 20 points per decade from 1e-3 to 1 mol/L, each node rounded to 12 significant
# digits (the exact doubles solved for and written out).
N_NODES = 61
NODES = np.array([float("%.12g" % 10.0 ** (-3.0 + i / 20.0)) for i in range(N_NODES)])
# Salts quoted in docs/effective_charge.md that are not nodes.
DOC_SALTS = [0.05, 0.14, 0.2, 0.5]

DOMAIN = 30.0  # x_X - x_a, in Debye lengths
LEVELS = (4000, 8000, 16000)


def _x_of_s(s):
    """Inverse of s = ln x + x: x = W(e^s)."""
    return lambertw(np.exp(s)).real


def shoot(b, xa, xi, domain, n):
    """Integrate inward from x_a + domain to x_a for amplitudes A = e^b (arrays over columns).

    Returns (psi, p, dpsi/db, dp/db) at x_a, with p = x dpsi/dx.
    """
    amp = np.exp(b)
    xx = xa + domain
    sa = np.log(xa) + xa
    sx = np.log(xx) + xx
    h = (sa - sx) / n
    j = np.arange(2 * n + 1)[:, None]
    xs = _x_of_s(sx[None, :] + j * (h[None, :] / 2.0))
    xs[0] = xx
    xs[-1] = xa
    g = 1.0 / (1.0 + xs)
    w = xs * xs * g
    psi0 = amp * k0(xx)
    p0 = -amp * xx * k1(xx)
    y = np.array([psi0, p0, psi0, p0])

    def rhs(k, y):
        return np.array([g[k] * y[1], w[k] * np.sinh(y[0]), g[k] * y[3], w[k] * np.cosh(y[0]) * y[2]])

    with np.errstate(all="ignore"):
        for i in range(n):
            k = 2 * i
            f1 = rhs(k, y)
            f2 = rhs(k + 1, y + (h / 2.0) * f1)
            f3 = rhs(k + 1, y + (h / 2.0) * f2)
            f4 = rhs(k + 2, y + h * f3)
            y = y + (h / 6.0) * (f1 + 2.0 * f2 + 2.0 * f3 + f4)
    return y


def residual(y, xi):
    """ln(-p(x_a)) - ln(2 xi), +inf where the trial solution blew up or has the wrong sign."""
    with np.errstate(all="ignore"):
        ok = np.isfinite(y[1]) & (y[1] < 0.0)
        return np.where(ok, np.log(np.abs(y[1])) - np.log(2.0 * xi), np.inf)


def bracket(xa, xi, domain, n=500, iterations=30):
    """Bisection in b = ln A; the linear-DH amplitude is an upper bound (sinh psi > psi)."""
    hi = np.log(2.0 * xi / (xa * k1(xa)))
    lo = hi - 12.0
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        big = residual(shoot(mid, xa, xi, domain, n), xi) > 0.0
        hi = np.where(big, mid, hi)
        lo = np.where(big, lo, mid)
    return 0.5 * (lo + hi)


def newton(b, xa, xi, domain, n, max_iter=8):
    """Newton on b = ln A with the variational sensitivities; returns b, psi(x_a), |last step|.

    Stops once the step |d ln A| is below 1e-14 (quadratic convergence: the next one would be at
    the rounding level), after at most max_iter iterations.
    """
    for _ in range(max_iter):
        y = shoot(b, xa, xi, domain, n)
        f = np.log(-y[1]) - np.log(2.0 * xi)
        step = f / (y[3] / y[1])
        b = b - step
        if np.max(np.abs(step)) < 1e-14:
            break
    return b, y[0], np.max(np.abs(step))


def solve_levels(
    salts, nu0=BARE_CHARGE_PER_NM, domain=DOMAIN, levels=LEVELS, b=None, temperature_k=TEMPERATURE_K
):
    """nu_eff (line-charge convention) at each level of resolution, and psi(a) at the finest."""
    salts = np.asarray(salts, dtype=float)
    l_b = bjerrum_length_nm(temperature_k)
    xa = RADIUS_NM / debye_length_nm(salts, temperature_k)
    xi = l_b * nu0
    if b is None:
        b = bracket(xa, xi, domain)
    out = []
    for n in levels:
        b, psi_a, last = newton(b, xa, xi, domain, n)
        out.append(np.exp(b) / (2.0 * l_b))
    return out, psi_a, last


def richardson(coarse, fine):
    return fine + (fine - coarse) / 15.0


def dop853_check(salt, domain=DOMAIN):
    """Independent solution: adaptive DOP853 in t = ln x, Brent on ln A."""
    xa = RADIUS_NM / float(debye_length_nm(salt, TEMPERATURE_K))
    xi = L_B * BARE_CHARGE_PER_NM
    xx = xa + domain

    def rhs(t, y):
        return [y[1], math.exp(2.0 * t) * math.sinh(y[0])]

    def blowup(t, y):
        return y[0] - 50.0

    blowup.terminal = True

    def f(b):
        amp = math.exp(b)
        sol = solve_ivp(
            rhs,
            (math.log(xx), math.log(xa)),
            [amp * k0(xx), -amp * xx * k1(xx)],
            method="DOP853",
            rtol=1e-13,
            atol=1e-300,
            events=blowup,
        )
        if sol.status == 1 or sol.y[1, -1] >= 0.0:
            return 10.0
        return math.log(-sol.y[1, -1]) - math.log(2.0 * xi)

    hi = math.log(2.0 * xi / (xa * k1(xa)))
    b = brentq(f, hi - 12.0, hi, xtol=1e-15, rtol=1e-15, maxiter=200)
    return math.exp(b) / (2.0 * L_B)


def lagrange4(xq, xs, ys):
    """The interpolation of src/model/effective_charge.rs: 4-point Lagrange in (ln c, ln nu)."""
    n = len(xs)
    j = int(np.searchsorted(xs, xq, side="right")) - 1
    j = min(max(j, 1), n - 3)
    idx = range(j - 1, j + 3)
    total = 0.0
    for i in idx:
        wgt = 1.0
        for m in idx:
            if m != i:
                wgt *= (xq - xs[m]) / (xs[i] - xs[m])
        total += wgt * ys[i]
    return total


def main():
    t_start = time.time()
    rust = "--rust" in sys.argv[1:]
    mids = np.sqrt(NODES[:-1] * NODES[1:])
    mids = np.array([float("%.12g" % m) for m in mids])
    checks = np.concatenate([mids, np.array(DOC_SALTS)])
    salts = np.concatenate([NODES, checks])
    n_nodes = len(NODES)

    # Resolution doubling at L = 30.
    (nu4, nu8, nu16), psi_a, last = solve_levels(salts)
    r48 = richardson(nu4, nu8)
    r816 = richardson(nu8, nu16)
    nu = r816
    disc_err = np.abs(r816 - r48) / nu
    raw_err = np.abs(nu16 - nu8) / nu
    # Domain doubling: L = 60 with the step count doubled as well.
    xa = RADIUS_NM / debye_length_nm(salts, TEMPERATURE_K)
    b0 = np.log(2.0 * L_B * nu)
    (n8, n16), _, _ = solve_levels(salts, domain=2 * DOMAIN, levels=(8000, 16000), b=b0)
    nu_l60 = richardson(n8, n16)
    dom_err = np.abs(nu_l60 - nu) / nu
    err = disc_err + dom_err
    # Independent DOP853 cross-check at a few salts.
    cross_salts = [0.001, 0.01, 0.14, 1.0]
    cross = []
    for c in cross_salts:
        k = int(np.argmin(np.abs(salts - c)))
        cross.append((c, dop853_check(c), nu[k]))
    cross_err = max(abs(d / v - 1.0) for _, d, v in cross)
    # Linear-limit self-check: nu' = nu_eff kappa a K1(kappa a) -> nu0 for nu0 -> 0.
    tiny = 1e-6
    lin_salts = np.array([0.001, 0.1, 1.0])
    (_, lin), _, _ = solve_levels(lin_salts, nu0=tiny, levels=(4000, 8000))
    lin_xa = RADIUS_NM / debye_length_nm(lin_salts, TEMPERATURE_K)
    lin_dev = np.max(np.abs(lin * lin_xa * k1(lin_xa) / tiny - 1.0))
    assert lin_dev < 1e-9, lin_dev

    # Temperature sensitivity (not tabulated): nu at 5 and 45 C at three salts.
    temp_salts = np.array([0.01, 0.14, 1.0])
    temp_rows = []
    for temp in (278.15, 318.15):
        (c4, c8), _, _ = solve_levels(temp_salts, levels=(4000, 8000), temperature_k=temp)
        temp_rows.append((temp, richardson(c4, c8)))

    debye = debye_length_nm(salts, TEMPERATURE_K)
    nu_cyl = nu * xa * k1(xa)
    max_err = float(np.max(err))

    # Interpolation error of the Rust scheme at the check points (reported; the test's tolerance).
    ln_nodes = np.log(NODES)
    ln_nu_nodes = np.log(np.array([float("%.12e" % v) for v in nu[:n_nodes]]))
    interp_err = [
        abs(math.exp(lagrange4(math.log(c), ln_nodes, ln_nu_nodes)) / v - 1.0)
        for c, v in zip(checks, nu[n_nodes:])
    ]
    max_interp = max(interp_err)

    header = [
        "# Effective linear charge density of DNA from the nonlinear Poisson-Boltzmann equation.",
        "# Generated by scripts/gen_effective_charge.py (see its docstring and docs/effective_charge.md).",
        "# Cylinder radius a = 1.0 nm, bare charge nu0 = 2 e / 0.34 nm, 1:1 salt, T = 298.15 K,",
        "# l_B = %.12g nm (Malmberg-Maryott eps_r = %.12g), lambda_D as in src/params.rs."
        % (L_B, water_relative_permittivity(TEMPERATURE_K)),
        "# Convention: LINE charge. The PB far field psi = e phi/kT -> 2 l_B nu K0(rho/lambda_D);",
        "# nu is the charge per nm (in e) of the Marko-Siggia interaction kT l_B nu^2 K0(d/lambda_D).",
        "# DH-cylinder convention (psi -> 2 l_B nu' K0(kappa rho)/(kappa a K1(kappa a))):",
        "# nu' = nu * kappa a K1(kappa a), with kappa a = 1.0 nm / debye_nm.",
        "# Estimated relative numerical error of nu (resolution + domain doubling): max %.1e." % max_err,
    ]
    with open(ROOT / "tests/data/effective_charge.csv", "w") as fh:
        fh.write("\n".join(header) + "\n")
        fh.write("salt_molar,debye_nm,nu_per_nm\n")
        for i in range(n_nodes):
            fh.write("%r,%.12e,%.12e\n" % (float(NODES[i]), debye[i], nu[i]))
    with open(ROOT / "tests/data/effective_charge_check.csv", "w") as fh:
        fh.write("\n".join(header[:9]) + "\n")
        fh.write("# Off-node check values: geometric midpoints of consecutive nodes, then 0.05, 0.14,\n")
        fh.write("# 0.2, 0.5 mol/L, solved directly (not interpolated). Estimated error as above.\n")
        fh.write(
            "# Max relative error of the 4-point Lagrange (ln c, ln nu) interpolation at these points:"
            " %.2e.\n" % max_interp
        )
        fh.write("salt_molar,debye_nm,nu_per_nm\n")
        for i in range(n_nodes, len(salts)):
            fh.write("%r,%.12e,%.12e\n" % (float(salts[i]), debye[i], nu[i]))

    print("l_B = %.12g nm, xi = l_B nu0 = %.12g" % (L_B, L_B * BARE_CHARGE_PER_NM))
    print("last Newton step |d ln A| = %.1e" % last)
    print("max relative |nu16000 - nu8000| (raw RK4)          = %.2e" % np.max(raw_err))
    print("max relative |R(8000,16000) - R(4000,8000)|        = %.2e" % np.max(disc_err))
    print("max relative |R(L=60) - R(L=30)|                   = %.2e" % np.max(dom_err))
    print("max relative |DOP853 - table| at %s M = %.2e" % (cross_salts, cross_err))
    print("linear-limit self-check max |nu'/nu0 - 1|          = %.2e" % lin_dev)
    print("max interpolation error at the check points        = %.2e" % max_interp)
    print()
    print("salt_M   debye_nm   kappa_a    nu_line(e/nm)   nu_DHcyl(e/nm)  psi(a)   rel.err")
    for c in [0.001, 0.01, 0.05, 0.1, 0.14, 0.2, 0.5, 1.0]:
        k = int(np.argmin(np.abs(salts - c)))
        print(
            "%-7g  %.6f   %.6f   %.10f   %.10f   %.5f  %.1e"
            % (salts[k], debye[k], xa[k], nu[k], nu_cyl[k], psi_a[k], err[k])
        )
    print("temperature sensitivity, nu (e/nm) at", [float(c) for c in temp_salts], "M:")
    for temp, vals in temp_rows:
        print("  T = %.2f K: %s" % (temp, ", ".join("%.6f" % v for v in vals)))
    print("DOP853 cross-check:", ", ".join("%g M: %.12f vs %.12f" % t for t in cross))
    if rust:
        print()
        print("/// The Poisson–Boltzmann table: (c in mol/L, ν in e/nm) at 298.15 K, generated by")
        print("/// `python3 scripts/gen_effective_charge.py --rust` (same values as `tests/data/effective_charge.csv`).")
        print("const TABLE: [(f64, f64); %d] = [" % n_nodes)
        for i in range(n_nodes):
            print("    (%r, %.12e)," % (float(NODES[i]), nu[i]))
        print("];")
    print("time %.1f s" % (time.time() - t_start), file=sys.stderr)


if __name__ == "__main__":
    main()
