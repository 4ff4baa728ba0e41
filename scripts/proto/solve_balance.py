"""Item 3 (balance, corrected eq 17) and item 4 (variational, corrected eq 25) on the grid."""
import sys, mpmath as mp
from loop import set_dps
from plecto import solve_blocks as solve, report, dlk_for_fraction
set_dps(0)
methods = sys.argv[1:] or ['balance', 'variational']
b0 = {'balance': 0.485, 'variational': 1.055}
rows = []
for F in [0.5, 1, 2, 3, 4]:
    for Lnm in [1000, 1250, 1500]:
        mp.mp.dps = 30
        for meth in methods:
            mp.mp.dps = 30
            # Delta Lk (rounded to 0.1) such that this method's plectoneme holds ~40% of L
            dlk = dlk_for_fraction(mp.mpf(F), Lnm, mp.mpf('0.4'), b0[meth])
            x, res, sc = solve(mp.mpf(F), Lnm, dlk, meth, b0[meth])
            R = report(x, F, Lnm, dlk, sc)
            mx = max(abs(v) for v in res)
            print(f"{meth:11s} F={F} L={Lnm} dLk={float(dlk):.1f} | b={mp.nstr(R['b'],15)} M3={mp.nstr(R['M3'],13)} "
                  f"r={mp.nstr(R['r_nm'],13)} alpha={mp.nstr(R['alpha'],13)} m={mp.nstr(R['m'],13)} "
                  f"2L2={mp.nstr(R['twoL2_nm'],13)} L1={mp.nstr(R['L1_nm'],13)} s1={mp.nstr(R['s1_nm'],13)} "
                  f"ln_eps={mp.nstr(R['ln_eps'],10)} ext={mp.nstr(R['ext_nm'],13)} G={mp.nstr(R['G_pNnm'],13)} "
                  f"Wloop={mp.nstr(R['Wloop'],13)} maxres={mp.nstr(mx,3)}", flush=True)
