"""Mirror test: b -> -b must give the same r, |alpha|, and the same eq 17 / eq 25 residuals (signs as coded)."""
import mpmath as mp
from loop import Loop
from glue import find_s1, helix
from plecto import r17, r25, r25_printed
mp.mp.dps = 30
for b in [0.4816228973772463, 1.051331487339839]:
    out = []
    for sb in (1, -1):
        lp = Loop(sb * b, 0); s1 = find_s1(lp, 'max'); H = helix(lp, s1)
        out.append((H['r'], abs(H['alpha']), r17(H, sb * b), r25(H, sb * b), r25_printed(H, sb * b), H['A'] * H['Q']))
    print(f"b=±{b}: d r={mp.nstr(out[0][0]-out[1][0],3)} d|alpha|={mp.nstr(out[0][1]-out[1][1],3)} "
          f"eq17c: {mp.nstr(out[0][2],6)} vs {mp.nstr(out[1][2],6)}; eq25c: {mp.nstr(out[0][3],6)} vs {mp.nstr(out[1][3],6)}; "
          f"printed eq25: {mp.nstr(out[0][4],6)} vs {mp.nstr(out[1][4],6)}; AQ: {mp.nstr(out[0][5],6)} vs {mp.nstr(out[1][5],6)}")
