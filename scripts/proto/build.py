"""Build the glued plectoneme (homoclinic or finite loop) as sampled points/tangents; C2-symmetric about y."""
import numpy as np, mpmath as mp
from glue import helix

def rot(T, v):
    """rotation about the y axis taking the (x,z)-angle psi to psi+T (v: (...,3))."""
    c, s = np.cos(T), np.sin(T)
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    return np.stack([c * x - s * z, y, s * x + c * z], axis=-1)

C2 = np.array([-1.0, 1.0, -1.0])

def loop_samples(lp, s_a, s_b, n):
    """midpoint samples on [s_a, s_b]: positions, tangents, weight."""
    h = (s_b - s_a) / n
    s = s_a + h * (np.arange(n) + 0.5)
    P = np.empty((n, 3)); T = np.empty((n, 3))
    for i, si in enumerate(s):
        p, t, _, _ = lp.state(mp.mpf(si))
        P[i] = [float(x) for x in p]; T[i] = [float(x) for x in t]
    return P, T, h

def built(lp, s1, m, s_end, h_target):
    """return list of pieces (P, T, h) covering u in [0, s1 + L2 + (s_end - s1)] (the u>0 half),
    the helix dict, L2, Theta, end point, end direction d."""
    H = helix(lp, s1)
    r, A, Q, B, D = (float(H[k]) for k in ('r', 'A', 'Q', 'B', 'D'))
    s1f = float(s1)
    L2 = 2 * np.pi * m / abs(A)              # = 2 pi m r sec(alpha), since |A| r = cos(alpha)
    Th = A * L2
    pieces = []
    n = max(4, int(np.ceil(s1f / h_target)))
    pieces.append(loop_samples(lp, 0.0, s1f, n))
    n = max(4, int(np.ceil(L2 / h_target))); h = L2 / n
    sg = h * (np.arange(n) + 0.5)
    Ph = np.stack([r * np.cos(A * sg + B), Q * sg + D, r * np.sin(A * sg + B)], -1)
    Thh = np.stack([-A * r * np.sin(A * sg + B), Q * np.ones_like(sg), A * r * np.cos(A * sg + B)], -1)
    pieces.append((Ph, Thh, h))
    n = max(4, int(np.ceil((s_end - s1f) / h_target)))
    P, T, h = loop_samples(lp, s1f, s_end, n)
    pieces.append((rot(Th, P) + np.array([0, Q * L2, 0]), rot(Th, T), h))
    p_end, t_end, _, _ = lp.state(mp.mpf(s_end))
    E = rot(Th, np.array([float(x) for x in p_end])) + np.array([0, Q * L2, 0])
    d = rot(Th, np.array([0.0, 0.0, 1.0]))
    return pieces, H, L2, Th, E, d

def full_curve(pieces):
    """both halves, ordered along u from -u_end to +u_end: positions, tangents, weights."""
    P = np.concatenate([p[0] for p in pieces]); T = np.concatenate([p[1] for p in pieces])
    W = np.concatenate([np.full(len(p[0]), p[2]) for p in pieces])
    Pm = (P * C2)[::-1]; Tm = (-(T * C2))[::-1]
    return np.concatenate([Pm, P]), np.concatenate([Tm, T]), np.concatenate([W[::-1], W])

def gauss_writhe(P, T, W, E1, E2, d, chunk=1500):
    """Gauss double integral (midpoint rule) over the curve plus exact contributions of the half-lines
    E1 + tau d (tau>0, the +end) and E2 - tau d (the -end), tangent d ('closure at infinity')."""
    n = len(P); tot = 0.0
    for i0 in range(0, n, chunk):
        i1 = min(n, i0 + chunk)
        Rij = P[i0:i1, None, :] - P[None, :, :]
        cr = np.cross(T[i0:i1, None, :], T[None, :, :])
        num = np.einsum('ijk,ijk->ij', cr, Rij)
        den = np.einsum('ijk,ijk->ij', Rij, Rij) ** 1.5
        with np.errstate(divide='ignore', invalid='ignore'):
            g = np.where(den > 0, num / den, 0.0)
        idx = np.arange(i0, i1); g[idx - i0, idx] = 0.0
        tot += np.sum(g * W[i0:i1, None] * W[None, :])
    txd = np.cross(T, d)
    w1 = P - E1; a1 = w1 @ d; n1 = np.linalg.norm(w1, axis=1)
    w2 = P - E2; a2 = w2 @ d; n2 = np.linalg.norm(w2, axis=1)
    tot += 2 * np.sum(W * np.einsum('ij,ij->i', txd, w1) / (n1 * (n1 - a1)))
    tot += 2 * np.sum(W * np.einsum('ij,ij->i', txd, w2) / (n2 * (n2 + a2)))
    return tot / (4 * np.pi)
