import mpmath as mp
from loop import Loop, set_dps
from glue import find_s1, helix
set_dps(0)
mp.mp.dps = 20
res = {}
for branch in ['max', 'min']:
    sg = None
    for i in range(1, 140):
        b = mp.mpf(i) / 100
        lp = Loop(b, 0)
        try:
            s1 = find_s1(lp, branch, sg)
        except Exception as e:
            print(branch, 'ends before b=', b); break
        sg = s1
        H = helix(lp, s1)
        r, a, tau = H['r'], abs(H['alpha']), H['tau']
        c = {}
        c['17c'] = (b - tau) * mp.sqrt(H['R2'] + tau**2) - 1
        c['17p'] = (b + tau) * mp.sqrt(2*b**2*(1-H['z']) + tau**2) - 1
        c['17x'] = (b + tau) * mp.sqrt(H['R2'] + tau**2) - 1   # corrected moment, printed torsion sign
        for s3 in (1, -1):
            for sM in (1, -1):
                c[f'25 b{s3:+d} M{sM:+d}'] = -2/r*mp.cos(a)**3*mp.sin(a) + s3*b*mp.cos(2*a) + sM*H['X1']*mp.sin(a)
        for k, v in c.items():
            res.setdefault((branch, k), []).append((float(b), float(v)))
for (br, k), lst in res.items():
    roots = [round((lst[i][0]+lst[i+1][0])/2, 3) for i in range(len(lst)-1) if lst[i][1]*lst[i+1][1] < 0]
    print(br, k, 'range', f"{min(v for _,v in lst):.3f}..{max(v for _,v in lst):.3f}", 'sign changes near b =', roots)
