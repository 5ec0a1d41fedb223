"""Can bond weights make a uniform stress along a stepped flaw an equilibrium?  (issue 10,
"stress next to cracks"; an experiment in numpy, not the package's code.)

bench/face_equilibrium/run.py measures the spurious force next to a closed flaw at an angle
to the lattice: under a uniform stress P a particle k feels f_k = P d_k with

    d_k = V_k sum_j (L_k + L_j) g_kj,   g_kj = w_kj X_kj,   L_k = (sum_j g_kj (x) X_kj)^-1

(doc/theory.rst eqs. 3-6, 11), and d_k has a component along the face where the cut is a
staircase.  This script scales each bond's gradient weight by a factor exp(alpha_ij), the same
from both ends, so that the energy form (the forces stay the gradient of sum_i V_i W(F_i)) and
the patch test (L is recomputed from the scaled weights) are kept, and solves for the alphas of
the bonds within 6 dx of the flaw by minimal-norm Gauss-Newton steps on the divergence
condition: d_k along the face normal for the particles that lost a bond to the flaw, d_k = 0
for the others within 9.5 dx.  It reports the largest face force (in sigma dx, as run.py) and
the factors.  The same plate as run.py (80 x 80 particles, flaw 40 dx through the centre,
offset from the rows by 0.25 and 0.38 dx, cubic kernel, h = 1.5 dx).

    .venv/bin/python bench/face_equilibrium/divergence_weights.py [--theta 10] [--iters 8]

About a minute per angle.  Findings: doc/decisions.rst, "Stress next to cracks".
"""

import argparse
import math

import numpy as np

H = 1.5    # smoothing length in spacings; support 2h


def kernel_gradient_weight(r):
    """W'(r) / r of the 2D cubic spline (the constant factor does not change the solution)."""
    q = r / H
    d = np.where(q < 1, -3 * q + 2.25 * q * q, np.where(q < 2, -0.75 * (2 - q) ** 2, 0.0))
    return d / r


class Plate:
    def __init__(self, n, flaw, theta):
        self.P = np.array([(i, j) for j in range(n) for i in range(n)], float)
        centre = np.array([(n - 1) / 2 + 0.25, (n - 1) / 2 + 0.38])
        self.t = np.array([math.cos(math.radians(theta)), math.sin(math.radians(theta))])
        self.n = np.array([-self.t[1], self.t[0]])
        A = centre - 0.5 * flaw * self.t
        self.length = flaw
        rel = self.P - A
        self.s, self.d = rel @ self.t, rel @ self.n
        s, d = self.s, self.d
        self.dist = np.where(s < 0, np.hypot(s, d), np.where(s > flaw, np.hypot(s - flaw, d), np.abs(d)))
        near = np.nonzero(self.dist < 16)[0]    # every bond that the constrained d_k depend on
        self.near = np.zeros(len(self.P), bool)
        self.near[near] = True
        pairs = []
        for a in near:
            r = np.hypot(*(self.P[near] - self.P[a]).T)
            pairs += [(a, b) for b in near[(r > 0) & (r < 2 * H)] if b > a]
        pairs = np.array(pairs)
        da, db = d[pairs[:, 0]], d[pairs[:, 1]]
        cross = da * db < 0
        sc = s[pairs[:, 0]] + da / (da - db) * (s[pairs[:, 1]] - s[pairs[:, 0]])
        cross &= (sc >= 0) & (sc <= flaw)
        self.bonds = pairs[~cross]
        self.lost = np.zeros(len(self.P), bool)
        self.lost[pairs[cross].ravel()] = True
        self.X = self.P[self.bonds[:, 1]] - self.P[self.bonds[:, 0]]
        self.w0 = kernel_gradient_weight(np.hypot(*self.X.T))
        self.XX = np.einsum("bi,bj->bij", self.X, self.X)
        self.free = np.nonzero((self.dist[self.bonds[:, 0]] < 6) & (self.dist[self.bonds[:, 1]] < 6))[0]
        self.constrained = np.nonzero(self.dist < 9.5)[0]
        self.incident = [[] for _ in self.P]
        for b, (i, j) in enumerate(self.bonds):
            self.incident[i].append(b)
            self.incident[j].append(b)
        self.row = {}
        rows = 0
        for k in self.constrained:
            self.row[k] = rows
            rows += 1 if self.lost[k] else 2
        self.rows = rows

    def state(self, alpha):
        w = self.w0 * np.exp(alpha)
        M = np.zeros((len(self.P), 2, 2))
        np.add.at(M, self.bonds[:, 0], w[:, None, None] * self.XX)
        np.add.at(M, self.bonds[:, 1], w[:, None, None] * self.XX)
        M[~self.near] = np.eye(2)
        L = np.linalg.inv(M)
        v = np.einsum("bij,bj->bi", L[self.bonds[:, 0]] + L[self.bonds[:, 1]], self.X) * w[:, None]
        d = np.zeros((len(self.P), 2))
        np.add.at(d, self.bonds[:, 0], v)
        np.add.at(d, self.bonds[:, 1], -v)
        return w, L, d

    def condition(self, k, vec):
        """The divergence condition of particle k: the face component for a face particle."""
        return [vec @ self.t] if self.lost[k] else list(vec)

    def residual(self, d):
        r = np.zeros(self.rows)
        for k in self.constrained:
            c = self.condition(k, d[k])
            r[self.row[k]:self.row[k] + len(c)] = c
        return r

    def jacobian(self, w, L):
        J = np.zeros((self.rows, len(self.free)))
        for col, b in enumerate(self.free):
            p, q = self.bonds[b]
            dd = {}
            v = w[b] * (L[p] + L[q]) @ self.X[b]          # the bond's own term
            dd[p] = dd.get(p, 0) + v
            dd[q] = dd.get(q, 0) - v
            for m in (p, q):                               # through L_p and L_q
                dL = -L[m] @ (w[b] * self.XX[b]) @ L[m]
                for bb in self.incident[m]:
                    i, j = self.bonds[bb]
                    vv = w[bb] * dL @ self.X[bb]
                    dd[i] = dd.get(i, 0) + vv
                    dd[j] = dd.get(j, 0) - vv
            for k, vec in dd.items():
                if k in self.row:
                    c = self.condition(k, vec)
                    J[self.row[k]:self.row[k] + len(c), col] = c
        return J

    def face_force(self, d):
        """Largest |f| / (sigma dx) for P = sigma t (x) t within 3 dx of the flaw, 4 dx from its tips."""
        sel = (self.s > 4) & (self.s < self.length - 4) & (np.abs(self.d) < 3)
        return float(np.abs(d[sel] @ self.t).max())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--theta", type=float, default=10.0, help="flaw angle to the lattice rows (deg)")
    ap.add_argument("--iters", type=int, default=8)
    args = ap.parse_args()
    plate = Plate(80, 40, args.theta)
    alpha = np.zeros(len(plate.bonds))
    w, L, d = plate.state(alpha)
    print(f"theta {args.theta:g} deg: {len(plate.free)} free bond weights, {plate.rows} conditions")
    print(f"before: largest face force {plate.face_force(d):.3g} sigma dx, largest condition "
          f"{np.abs(plate.residual(d)).max():.3g}")
    for it in range(args.iters):
        J, r = plate.jacobian(w, L), plate.residual(d)
        # the minimal-norm alpha of the linearised conditions, approached by steps of at most 1
        target = np.linalg.lstsq(J, J @ alpha[plate.free] - r, rcond=None)[0]
        step = target - alpha[plate.free]
        step *= min(1.0, 1.0 / np.abs(step).max())
        alpha[plate.free] += step
        w, L, d = plate.state(alpha)
        a = alpha[plate.free]
        print(f"step {it + 1}: largest face force {plate.face_force(d):.3g} sigma dx, largest condition "
              f"{np.abs(plate.residual(d)).max():.3g}; alpha {a.min():.2f} .. {a.max():.2f}, "
              f"{int((np.abs(a) > 0.5).sum())} beyond +-0.5")


if __name__ == "__main__":
    main()
