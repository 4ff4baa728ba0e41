"""Long-rod (homoclinic) roots of corrected eq 17 and corrected eq 25 with eq 13: universal dimensionless values."""
import mpmath as mp
from loop import Loop
from glue import find_s1, helix, tang
from plecto import r17, r25, r17_printed, r25_printed
mp.mp.dps = 40
for name, fn, b0 in [('eq17 corrected', r17, 0.485), ('eq25 corrected', r25, 1.055)]:
    def sys2(b, s1):
        lp = Loop(b, 0); H = helix(lp, s1)
        return [tang(lp, s1), fn(H, b)]
    s10 = find_s1(Loop(b0, 0), 'max')
    b, s1 = mp.findroot(sys2, (mp.mpf(b0), s10), tol=mp.mpf(10)**-35)
    lp = Loop(b, 0); H = helix(lp, s1)
    print(name)
    for k in ['r', 'A', 'Q', 'alpha', 'tau', 'B', 'D', 'X1', 'Y1', 'Z1', 'R2']:
        print(f"   {k:6s} = {mp.nstr(H[k], 16)}")
    print(f"   b      = {mp.nstr(b, 16)}\n   s1     = {mp.nstr(s1, 16)}\n   W_loop = {mp.nstr(lp.writhe(), 16)}"
          f"\n   2 sin(alpha) (writhe per turn pair) = {mp.nstr(2*mp.sin(abs(H['alpha'])), 16)}"
          f"\n   2 pi/|A| (helix length per turn) = {mp.nstr(2*mp.pi/abs(H['A']), 16)}"
          f"\n   printed eq17 residual there = {mp.nstr(r17_printed(H, b), 6)}, printed eq25 residual = {mp.nstr(r25_printed(H, b), 6)}")
