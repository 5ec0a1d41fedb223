"""Plot the simulated P-wave pulse against the analytical u(x - c_p t) and report the
measured wave speed. Reads dump.profile (columns id x y ux_m) and log.elastic_wave (thermo
columns Step time_s pe_J ke_J etotal_J) written by in.elastic_wave in the current directory,
and writes elastic_wave.png there:

    bash tools/run_example.sh elastic_wave      # runs it in examples/elastic_wave/run/
"""

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from lammps_gpd.dump import read_dump
from lammps_gpd.logfile import read_thermo

# material and pulse parameters, as in in.elastic_wave and potentials/rock.gpd (granite)
E, nu, rho = 69.0e9, 0.26, 2650.0
dx, width, amp = 1.0e-3, 20.0e-3, 1.0e-7
dt = 5.0e-8
lam = E * nu / ((1 + nu) * (1 - 2 * nu))
mu = E / (2 * (1 + nu))
cp = np.sqrt((lam + 2 * mu) / rho)

snaps = read_dump("dump.profile")
step0, box, first = snaps[0]
L = box[0][1] - box[0][0]
X = first["x"] - first["ux_m"]            # reference positions
x0 = box[0][0] + 0.25 * L


def analytical(X, t, c):
    """u(X, t) = amp exp(-((X - x0 - c t) / width)^2), periodic along the bar."""
    s = (X - x0 - c * t + 0.5 * L) % L - 0.5 * L
    return amp * np.exp(-((s / width) ** 2))


def column_mean(snap):
    X = snap["x"] - snap["ux_m"]
    cols = np.round((X - X.min()) / dx).astype(int)
    n = cols.max() + 1
    xs = np.bincount(cols, weights=X, minlength=n) / np.bincount(cols, minlength=n)
    us = np.bincount(cols, weights=snap["ux_m"], minlength=n) / np.bincount(cols, minlength=n)
    return xs, us


def fitted_speed(snaps):
    """Speed from least squares of the pulse centre position against time."""
    times, centres = [], []
    for step, _, snap in snaps:
        xs, us = column_mean(snap)
        t = (step - step0) * dt
        guess = x0 + cp * t
        # unwrap around the expected position, then take the centroid of u
        rel = (xs - guess + 0.5 * L) % L - 0.5 * L
        w = np.clip(us, 0.0, None)
        centres.append(guess + np.sum(w * rel) / np.sum(w))
        times.append(t)
    p = np.polyfit(times, centres, 1)
    return p[0]


c_meas = fitted_speed(snaps)
err = (c_meas - cp) / cp
print(f"c_p analytical {cp:.2f} m/s, measured {c_meas:.2f} m/s, error {100 * err:+.3f} %")

fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 7))
for step, _, snap in snaps[:: max(1, len(snaps) // 4)]:
    t = (step - step0) * dt
    xs, us = column_mean(snap)
    line, = ax1.plot(xs * 1e3, us * 1e9, ".", ms=3, label=f"GPD t = {t * 1e6:.1f} µs")
    xa = np.linspace(xs.min(), xs.max(), 2000)
    ax1.plot(xa * 1e3, analytical(xa, t, cp) * 1e9, "-", lw=1, color=line.get_color())
ax1.set_xlabel("x (mm)")
ax1.set_ylabel("u_x (nm)")
ax1.set_title(f"P-wave in a periodic granite bar: c_p = {cp:.1f} m/s, measured {c_meas:.1f} m/s "
              f"({100 * err:+.2f} %)", fontsize=10)
ax1.legend(fontsize=8, loc="upper right")

thermo = read_thermo("log.elastic_wave", run=-1)
e0 = thermo["etotal_J"][0]
ax2.plot(thermo["time_s"] * 1e6, (thermo["etotal_J"] - e0) / thermo["pe_J"].max(), "k-")
ax2.set_xlabel("t (µs)")
ax2.set_ylabel("(E_tot - E_tot(0)) / max pe")
ax2.set_title("energy conservation (no viscosity)", fontsize=10)
fig.tight_layout()
fig.savefig("elastic_wave.png", dpi=120)
print("wrote elastic_wave.png")
