"""Spring force against time for examples/stick_slip, with the rigid-block predictions.

    python ../plot.py [stick_slip.txt]   # in the run folder: writes stick_slip.png, prints the events
    bash tools/run_example.sh stick_slip # from the repository root: runs the example, then this

The .txt holds the columns time(s) spring_force(N) block_x(m) sticking slipping after two '#'
lines (the parameters; the column names); the figure is written next to it.

A rigid block of weight N and mass M pulled through a spring of stiffness k at speed v starts
to slip at mu_s N and then oscillates about mu_k N (doc/theory.rst §4.3, eq. 29): the spring
force falls by 2 A, A = sqrt(((mu_s - mu_k) N)^2 + (k v / omega)^2), omega = sqrt(k / M), and
the block sticks again when the spring force is back up at (2 mu_k - mu_s) N; for
k v / omega << (mu_s - mu_k) N the drop is 2 (mu_s - mu_k) N, the quasi-static rigid-block value.
With velocity weakening the rigid block is integrated with the same law (rigid_block_event).
"""

import math
import re
import sys

import numpy as np


def read(path):
    """(header dict, columns time, force, block_x, sticking, slipping) of a stick_slip.txt."""
    with open(path) as fh:
        first = fh.readline()
    head = {}
    for key, pattern in [("v_c", r"vc ([0-9.eE+-]+) m/s"), ("N", r"weight ([0-9.eE+-]+)"), ("M", r"block mass ([0-9.eE+-]+)"),
                         ("mu_s", r"mu_s ([0-9.eE+-]+)"), ("mu_k", r"mu_k ([0-9.eE+-]+)"),
                         ("k", r"k ([0-9.eE+-]+) N/m"), ("v", r"v ([0-9.eE+-]+) m/s")]:
        head[key] = float(re.search(pattern, first).group(1))
    return head, np.loadtxt(path)


def rigid_block_drop(head, quasi_static=True):
    """Force drop per event of a rigid block: 2 (mu_s - mu_k) N, or with the pull speed."""
    u0 = (head["mu_s"] - head["mu_k"]) * head["N"]
    if quasi_static:
        return 2.0 * u0
    omega = math.sqrt(head["k"] / head["M"])
    return 2.0 * math.hypot(u0, head["k"] * head["v"] / omega)


def rigid_block_event(head, v_c, steps=20000):
    """Drop of the spring force in one event of a rigid block with the velocity-weakening law
    mu(u) = mu_k + (mu_s - mu_k) exp(-u / v_c) (v_c = 0: mu_k), integrated from the onset of
    slip (spring force mu_s N, block at rest) to the moment it sticks again."""
    N, M, k, v = head["N"], head["M"], head["k"], head["v"]
    mu_s, mu_k = head["mu_s"], head["mu_k"]
    omega = math.sqrt(k / M)
    dt = 2.0 * math.pi / omega / steps
    spring, u = mu_s * N, 0.0          # spring force, block velocity
    high = low = spring
    moving = False
    for _ in range(20 * steps):        # with weakening the block creeps before it runs away
        mu = mu_k + (mu_s - mu_k) * math.exp(-u / v_c) if v_c > 0 else mu_k
        u = max(0.0, u + dt * (spring - mu * N) / M)
        spring += dt * k * (v - u)
        high, low = max(high, spring), min(low, spring)
        moving = moving or u > v
        if moving and u == 0.0:
            return high - low
    raise RuntimeError("the rigid block did not stick again")


def events(force, scale):
    """(peak, trough) index pairs of the spring force: a peak is a maximum followed by a fall of
    more than scale / 4, its trough the minimum before the force rises again by scale / 4."""
    ext, rising, best, ibest = [], True, force[0], 0
    for i, f in enumerate(force):
        if rising:
            if f > best:
                best, ibest = f, i
            elif f < best - scale / 4:
                ext.append(ibest)
                rising, best, ibest = False, f, i
        else:
            if f < best:
                best, ibest = f, i
            elif f > best + scale / 4:
                ext.append(ibest)
                rising, best, ibest = True, f, i
    return [(ext[m], ext[m + 1]) for m in range(0, len(ext) - 1, 2)]


def main(path="stick_slip.txt"):
    head, h = read(path)
    t, force = h[:, 0], h[:, 1]
    drop0, drop_v = rigid_block_drop(head), rigid_block_drop(head, quasi_static=False)
    drop_w = rigid_block_event(head, head["v_c"])
    N = head["N"]
    print(f"N {N:g} N: mu_s N {head['mu_s'] * N:.2f}, mu_k N {head['mu_k'] * N:.2f}; rigid-block drop "
          f"2 (mu_s - mu_k) N = {drop0:.2f} N ({drop_v:.2f} N at this pull speed, {drop_w:.2f} N "
          f"with v_c {head['v_c']:g} m/s)")
    for n, (p, q) in enumerate(events(force, drop0), 1):
        print(f"event {n}: slip at {force[p]:.2f} N = {force[p] / (head['mu_s'] * N):.4f} mu_s N, "
              f"drop {force[p] - force[q]:.2f} N ({(force[p] - force[q]) / drop0 - 1:+.2%} of the "
              f"rigid block)")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 3.6))
    ax.plot(t * 1e3, force, "k-", lw=1, label="spring force (GPD)")
    for mu, style, name in [(head["mu_s"], "--", r"$\mu_s N$"), (head["mu_k"], ":", r"$\mu_k N$"),
                            (2 * head["mu_k"] - head["mu_s"], "-.", r"$(2\mu_k-\mu_s) N$")]:
        ax.axhline(mu * N, ls=style, color="tab:red", lw=1, label=name)
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("spring force (N)")
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title("stick-slip of a bonded block: rigid-block levels in red", fontsize=9)
    fig.tight_layout()
    out = path.rsplit(".", 1)[0] + ".png"
    fig.savefig(out, dpi=130)
    print("wrote", out)


if __name__ == "__main__":
    main(*sys.argv[1:])
