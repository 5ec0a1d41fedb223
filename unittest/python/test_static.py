"""Static uniaxial compression: measured E and nu within 1 % of the input.

Scene: a free bar, long axis y, of 20 x 40 particles (2D, plane strain or plane
stress, thickness 1 m) or 6 x 18 x 6 particles (3D), dx = 1 mm, h = 1.5 dx, E = 50 GPa,
nu = 0.2 or 0.35.  The bottom and top particle layers carry equal and opposite
forces (fix addforce) equivalent to a uniform compressive traction sigma = 1e-4 E on
the end faces: per particle sigma * dx (2D, per unit thickness) or sigma * dx^2 (3D).
Lateral faces are free and so is the lateral motion of the loaded ends.  The bar is
relaxed to rest with fix viscous (about critical damping of its first longitudinal
mode) until the interior strain changes by less than 1e-6 (relative) per 200 steps.

Measurement: the homogeneous displacement gradient G (least squares u = G X + c)
of all particles in the middle third of the bar (|y - L/2| <= L/6), i.e. away from
the loaded ends, where the end-layer discretisation perturbs the field (Saint-Venant).

Expectation (linear elasticity, strain 1e-4 so SVK nonlinearity ~1e-4 is negligible):
  3D and 2D plane stress:  eps_yy = -sigma/E,           eps_xx = nu sigma/E
  2D plane strain:         eps_yy = -sigma (1-nu^2)/E,  eps_xx = nu (1+nu) sigma/E
                           (so eps_xx/eps_yy = -nu/(1-nu))
E and nu are recovered from (eps_xx, eps_yy) with these relations and must be within
1 % of the input (target of the brief).  In addition the mean interior Cauchy syy from
compute gpd/atom must equal the applied -sigma within 1 % (equilibrium).
"""

import math

import numpy as np
import pytest

import gpdtest

E_MOD, RHO, DX = 50e9, 2500.0, 1e-3
STRAIN = 1e-4
TOL = 0.01


def uniaxial(make_lmp, testrock, dim, nu, plane="strain", law="svk"):
    mat = testrock(rho=RHO, E=E_MOD, nu=nu)
    n = (20, 40) if dim == 2 else (6, 18, 6)
    ny = n[1]
    opts = (f"plane {plane}" if dim == 2 else "") + f" law {law}"
    lmp = make_lmp()
    lmp.commands_string(gpdtest.block_input(dim, n, mat, dx=DX, rho=RHO, pair_options=opts))

    sigma = STRAIN * E_MOD
    fy = sigma * DX ** (dim - 1)
    m = RHO * DX ** dim
    length = (ny - 1) * DX
    cp = gpdtest.p_wave_speed(RHO, E_MOD, nu, dim, plane)
    omega1 = math.pi * math.sqrt(E_MOD / RHO) / length
    dt = 0.8 * gpdtest.stable_dt(1.5 * DX, cp)      # below the stable step (eq. 15)
    lmp.commands_string(f"""
region top block INF INF {ny - 1.5} INF INF INF
region bot block INF INF INF 0.5 INF INF
group top region top
group bot region bot
timestep {dt!r}
fix nve all nve
fix damp all viscous {2.0 * m * omega1!r}
compute g all gpd/atom syy
run 0
""")
    X = gpdtest.atom_array(lmp, "x", dim)
    assert len(X) == np.prod(n)
    assert lmp.get_natoms() == np.prod(n)
    lmp.command(f"fix ltop top addforce 0 {-fy!r} 0")
    lmp.command(f"fix lbot bot addforce 0 {fy!r} 0")
    # the end groups are single full layers
    layer = np.prod(n) // ny
    lmp.command("variable ntop equal count(top)")
    lmp.command("variable nbot equal count(bot)")
    assert lmp.extract_variable("ntop") == layer and lmp.extract_variable("nbot") == layer

    y = X[:, 1]
    sel = np.abs(y - 0.5 * length) <= length / 6.0 + 1e-9
    design = np.hstack([X[sel], np.ones((sel.sum(), 1))])

    prev, converged, steps = None, False, 0
    for chunk in range(60):
        lmp.command("run 200 post no" if chunk == 0 else "run 200 pre no post no")
        steps += 200
        u = gpdtest.atom_array(lmp, "x", dim) - X
        coef, *_ = np.linalg.lstsq(design, u[sel], rcond=None)
        G = coef[:dim].T            # G[i, j] = du_i / dX_j
        if prev is not None and np.max(np.abs(G - prev)) < 1e-6 * abs(G[1, 1]):
            converged = True
            break
        prev = G
    assert converged, f"not at rest after {steps} steps"
    syy = gpdtest.compute_array(lmp, "g", 1)[sel].mean()

    exx, eyy = G[0, 0], G[1, 1]
    if dim == 3:
        ezz = G[2, 2]
        exx = 0.5 * (exx + ezz)     # the two lateral directions are equivalent
    if dim == 2 and plane == "strain":
        r = exx / eyy               # = -nu / (1 - nu)
        nu_m = r / (r - 1.0)
        e_m = -sigma * (1.0 - nu_m ** 2) / eyy
    else:
        nu_m = -exx / eyy
        e_m = -sigma / eyy
    return e_m, nu_m, syy / -sigma, steps


@pytest.mark.parametrize("nu", [0.2, 0.35])
@pytest.mark.parametrize("dim,plane", [(2, "strain"), (2, "stress"), (3, "strain")])
def test_uniaxial_compression_moduli(make_lmp, testrock, dim, plane, nu):
    e_m, nu_m, s_ratio, steps = uniaxial(make_lmp, testrock, dim, nu, plane)
    e_err, nu_err = e_m / E_MOD - 1.0, nu_m / nu - 1.0
    msg = (f"{dim}D {plane} nu={nu}: E error {e_err:+.3%}, nu error {nu_err:+.3%}, "
           f"syy/applied {s_ratio:.5f} ({steps} steps)")
    print(msg)
    assert abs(e_err) < TOL, msg
    assert abs(nu_err) < TOL, msg
    assert abs(s_ratio - 1.0) < TOL, msg


@pytest.mark.parametrize("dim,plane", [(2, "stress"), (3, "strain")])
def test_neohookean_small_strain_moduli(make_lmp, testrock, dim, plane):
    """law neohookean has the same lambda, mu: at strain 1e-4 it gives the same E and nu as
    the default law to O(strain) (here 1e-3 relative), within 1 % of the input."""
    e_n, nu_n, s_n, _ = uniaxial(make_lmp, testrock, dim, 0.2, plane, "neohookean")
    e_s, nu_s, _, _ = uniaxial(make_lmp, testrock, dim, 0.2, plane, "svk")
    msg = (f"{dim}D {plane}: neohookean E {e_n / E_MOD - 1:+.3%} nu {nu_n / 0.2 - 1:+.3%}; "
           f"svk E {e_s / E_MOD - 1:+.3%} nu {nu_s / 0.2 - 1:+.3%}")
    print(msg)
    assert abs(e_n / e_s - 1.0) < 1e-3 and abs(nu_n / nu_s - 1.0) < 1e-3, msg
    assert abs(e_n / E_MOD - 1.0) < TOL and abs(nu_n / 0.2 - 1.0) < TOL and abs(s_n - 1.0) < TOL, msg
