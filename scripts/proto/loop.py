"""End loop (docs/model.md §2) in mpmath, dimensionless: lambda = 1, Kb = 1, F = 1 (moments in Kb/lambda).
Parameters: b = M3*lambda/Kb and eps = z3 - 1 >= 0 (eps = 0: homoclinic). Complementary parameter m1 is carried."""
import mpmath as mp

def set_dps(eps):
    # need m1 ~ eps resolved in m = 1 - m1
    d = 30
    if eps > 0:
        d = max(30, int(-mp.log10(eps)) + 30)
    mp.mp.dps = d

class Loop:
    def __init__(self, b, eps):
        b = mp.mpf(b); eps = mp.mpf(eps)
        self.b, self.eps = b, eps
        self.opz1 = b**2 / (2 + eps)              # 1 + z1
        self.omz1 = 2 - self.opz1                 # 1 - z1
        if self.omz1 <= 0:
            raise ValueError("b^2 >= 2(2+eps): no loop")
        self.z1 = self.opz1 - 1
        d31 = self.omz1 + eps                     # z3 - z1
        self.beta = mp.sqrt(d31 / 2)
        self.m1 = eps / d31
        self.m = 1 - self.m1
        self.nu = self.omz1 / self.opz1
        self.h = 1 + self.omz1 * eps / 2          # h = (1+z1+z3-z1 z3)/2
        self.homo = (eps == 0)
        # pointwise (s-dependent) functions: the finite form differs from the homoclinic one by O(m1 cosh^2 v);
        # below 1e-28 (|v| < ~5 at any cut) use the homoclinic closed forms (mpmath's sn/cn/dn lose accuracy as m -> 1)
        self.homo_pt = self.homo or self.m1 < mp.mpf('1e-28')
        if not self.homo:
            self.K = mp.ellipk(self.m)
            self.E = mp.ellipe(self.m)
            self.L1 = 2 * self.K / self.beta
    # ---- pointwise ----
    def jac(self, s):
        v = self.beta * s
        if self.homo_pt:
            return v, mp.tanh(v), mp.sech(v), mp.sech(v)
        sn, cn, dn = (mp.ellipfun(k, v, m=self.m) for k in ('sn', 'cn', 'dn'))
        return v, sn, cn, dn
    def amp(self, sn, cn):
        return mp.atan2(sn, cn)
    def phi(self, s):
        v, sn, cn, dn = self.jac(s)
        if self.homo_pt:
            P = (v + mp.sqrt(self.nu) * mp.atan(mp.sqrt(self.nu) * mp.tanh(v))) * self.opz1 / 2
        else:
            P = mp.ellippi(-self.nu, self.amp(sn, cn), self.m)
        return self.b / (self.beta * self.opz1) * P
    def state(self, s):
        """returns P (3), t (3), z, R^2 at arclength s (|s| <= L1/2)."""
        s = mp.mpf(s)
        v, sn, cn, dn = self.jac(s)
        opz = self.opz1 + self.omz1 * sn**2
        z = self.z1 + self.omz1 * sn**2
        ph = self.phi(s)
        sq = mp.sqrt(self.omz1)
        X = sq * (-2 * self.beta * sn * dn * mp.cos(ph) + self.b * cn * mp.sin(ph)) / mp.sqrt(opz)
        Y = sq * (-2 * self.beta * sn * dn * mp.sin(ph) - self.b * cn * mp.cos(ph)) / mp.sqrt(opz)
        if self.homo_pt:
            Z = s * (1 + self.eps) - 2 * self.beta * mp.tanh(v)
        else:
            Z = s + self.eps * v / self.beta - 2 * self.beta * mp.ellipe(self.amp(sn, cn), self.m)
        sth = sq * cn * mp.sqrt(opz)
        t = [sth * mp.cos(ph), sth * mp.sin(ph), z]
        return [X, Y, Z], t, z, 2 * (self.h - z)
    # ---- loop-level ----
    def writhe(self):
        if self.homo:
            return 2 / mp.pi * mp.acos(self.b / 2)
        return self.b / (mp.pi * self.beta) * (2 * mp.ellippi(-self.nu, self.m) / self.opz1 - self.K)
    def deficit(self):
        if self.homo:
            return 4 * self.beta
        return 4 * self.beta * self.E - 2 * self.eps * self.K / self.beta
    def bending(self):
        """(Kb/2) int kappa^2 over the whole loop [-L1/2, L1/2] = delta + (h-1) L1 (units F*lambda)."""
        if self.homo:
            return 4 * self.beta
        return self.deficit() + (self.h - 1) * self.L1
