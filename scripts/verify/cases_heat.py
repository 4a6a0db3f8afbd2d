"""Heat-transfer cases: two spheres through one contact, and a sphere in a fluid.

two_sphere_conduction (tests/verify/test_heat_conduction.cpp): two fixed lumped steel
spheres (R = 5 mm, k = 40, rho = 7800, c = 500) placed at the overlap that real steel has
under 10 N (a = 55.5 um, H = 2 k a); T1 - T2 decays as exp(-2 H t / (m c)), tau = 230 s.
The deck's modulus is tiny: the spheres are fixed, so it only lifts the mechanical time-step
limit, which would otherwise cap dt far below the thermal scales studied here.

sphere_convection_bi* (tests/verify/test_thermal_sphere_convection.cpp and
test_heat_engine.cpp): one fixed sphere, R = 10 mm, k = 10, rho c = 1e6 (alpha = 1e-5,
t = 10 Fo s), from 300 K in a 400 K fluid with h = Bi k / R, to Fo = 0.2. The final
checkpoint gives the innermost shell node (at r = dr/2, compared with the series there) and
the surface temperature; the log's thermal energy gives the mean. The error is the largest
relative error in theta of the three.
"""
import math
import re
from string import Template

import analytic
import decks
import meltrun
from study import Case, Method

TWO = Template("""\
# Two fixed lumped steel spheres exchanging heat (scripts/verify, cases_heat.py)
$domain
materials {steel}
material_properties steel density 7800 youngsModulus 1e-3 poissonsRatio 0.3 &
    coefficientRestitution 0.5 coefficientFriction 0.3 thermalConductivity 40 thermalCapacity 500
enable_heat_transfer initial_particle_temperature 300
particle_template id ball material steel radius 0.005
$bodies
simulation_timestep $dt
write_to_terminal_timestep 1e9
simulate time $t
write_restart final.h5
""")

SPHERE = Template("""\
# Sphere in a fluid, shell model (scripts/verify, cases_heat.py)
$domain
materials {m}
material_properties m density 1000 youngsModulus 1e-3 poissonsRatio 0.3 coefficientRestitution 0.5 &
    coefficientFriction 0.5 thermalConductivity 10 thermalCapacity 1000
enable_heat_transfer initial_particle_temperature 300 internal_temperature_model shell &
    number_of_shells $n shell_solver $solver
enable_cfd_coupling fluid_temperature 400 heat_transfer_coefficient $h
particle_template id s material m radius 0.01
$bodies
simulation_timestep $dt
write_to_terminal_timestep 1e9
status_style {time,step,particles,id_heat.thermal_energy}
simulate time 2
write_restart final.h5
""")


def make_two_spheres(binary):
    R, E, NU, K, RHO, CP, F = 0.005, 2e11, 0.3, 40.0, 7800.0, 500.0, 10.0
    reff, estar = R / 2, E / (2 * (1 - NU * NU))
    a = (3 * F * reff / (4 * estar)) ** (1.0 / 3.0)
    overlap = a * a / reff
    x = R - overlap / 2
    # The engine's contact radius is sqrt(R* delta) of the placed overlap.
    a_placed = math.sqrt(reff * (2 * R - 2 * x))
    H = 2 * K * a_placed
    C = RHO * 4.0 / 3.0 * math.pi * R ** 3 * CP
    tau = C / (2 * H)

    # per^3 pairs (ids 2k+1 hot on the left, 2k+2), 30 mm apart; one hot region per column.
    spacing, per = 0.03, 10
    centres = decks.lattice(spacing, per)
    lines = []
    for cx, cy, cz in centres:
        lines += [decks.particle("ball", (cx - x, cy, cz), fixed=True), decks.particle("ball", (cx + x, cy, cz), fixed=True)]
    for i, cx in enumerate(sorted({c[0] for c in centres})):
        lines += [f"region id left{i} type block low {decks.vec((cx - spacing / 2, -1, -1))} high {decks.vec((cx, 1, 1))}",
                  f"set particle_property temperature 400 region left{i}"]
    bodies = "\n".join(lines)
    domain = decks.domain(centres, 0.02)

    def point(n, folder):
        dt = tau / n
        run = meltrun.run_deck(binary, TWO.substitute(domain=domain, bodies=bodies, dt=repr(dt), t=repr(tau)), folder)
        c = run.checkpoint("final.h5")
        t = c["step"] * dt
        T = c["temperature"]
        want = analytic.two_sphere_gap(100.0, H, C, t)
        gaps = T[0::2] - T[1::2]
        worst = gaps[abs(gaps / want - 1).argmax()]
        return {"setting": f"dt = tau/{n} = {dt:.3g} s", "dt": dt, "h": dt, "error": abs(worst / want - 1),
                "value": worst, "reference": want, "copies": len(gaps), **run.costs()}

    full = [10, 20, 40, 80, 160, 320, 640, 1280, 2560, 5120]
    quick = [10, 20, 40, 80, 160]
    return Case(
        name="two_sphere_conduction",
        title="Two-sphere conduction against the time step",
        about=(f"Two fixed lumped steel spheres (R = 5 mm, k = 40 W/m K) touching with the 10 N Hertz "
               f"contact radius a = {a_placed * 1e6:.2f} um, H = 2 k a = {H:.4g} W/K; "
               f"T1 - T2 = 100 K exp(-t/tau), tau = {tau:.2f} s. {len(centres)} pairs per run, far apart. "
               "Error: relative error of T1 - T2 at t = tau, worst pair."),
        methods=[Method("uniform model (forward Euler)", "dt", full, quick, point,
                        order=(0.9, 1.1), order_why="forward Euler is first order in dt",
                        max_error=0.06, error_why="n (dt/tau)^2 / 2 summed to t = tau is dt/(2 tau) <= 5 %")])


SPHERES = decks.lattice(0.03, 5)  # 125 fixed copies, 30 mm apart
SPHERE_BODIES = "\n".join(decks.particle("s", p, fixed=True) for p in SPHERES)
SPHERE_DOMAIN = decks.domain(SPHERES, 0.02)


def explicit_limit(binary, n, h, folder):
    """The engine's own explicit-shell stability limit, from its refusal of a too-large step."""
    try:
        meltrun.run_deck(binary, SPHERE.substitute(domain=SPHERE_DOMAIN, bodies=SPHERE_BODIES, n=n, solver="explicit",
                                                   h=h, dt="10"), folder)
    except meltrun.RunFailed as e:
        m = re.search(r"stable only for time steps below ([0-9.eE+-]+) s", str(e))
        if m:
            return float(m.group(1))
        raise
    raise RuntimeError("an explicit shell model ran at dt = 10 s: the stability check is missing")


def make_sphere(binary, bi):
    K, R, ALPHA = 10.0, 0.01, 1e-5
    h = bi * K / R
    series = analytic.SphereSeries(bi)
    C = 1000.0 * 1000.0 * 4.0 / 3.0 * math.pi * R ** 3
    fo_scale = ALPHA / R ** 2

    def measure(n, dt, solver, folder, setting, hres):
        text = SPHERE.substitute(domain=SPHERE_DOMAIN, bodies=SPHERE_BODIES, n=n, solver=solver, h=repr(h), dt=repr(dt))
        run = meltrun.run_deck(binary, text, folder)
        c = run.checkpoint("final.h5")
        fo = c["step"] * dt * fo_scale

        def theta(T):
            return (T - 400.0) / (300.0 - 400.0)

        # Worst copy for the centre and the surface; the log's energy gives the copies' mean.
        errs = {
            "err_centre": max(abs(theta(c["shell_temperature"][:, 0]) / series.theta(0.5 / n, fo) - 1)),
            "err_surface": max(abs(theta(c["temperature"]) / series.theta(1.0, fo) - 1)),
            "err_mean": abs(theta(run.rows[-1]["id_heat.thermal_energy"] / (C * len(SPHERES))) / series.mean(fo) - 1),
        }
        return dict(setting=setting, dt=dt, shells=n, h=hres, error=max(errs.values()), **run.costs(), **errs)

    def shells_implicit(n, folder):
        return measure(n, 1e-4, "implicit", folder, f"N = {n}, dFo = 1e-5", 1.0 / n)

    def dt_implicit(dfo, folder):
        return measure(80, dfo * 10, "implicit", folder, f"N = 80, dFo = {dfo:g}", dfo)

    limits = {}

    def explicit_dt(n, folder):
        """0.9 of the engine's explicit limit for N shells, rounded down to divide t = 2 s."""
        if n not in limits:
            limits[n] = explicit_limit(binary, n, repr(h), folder + "_limit")
        return 2.0 / math.ceil(2.0 / (0.9 * limits[n]))

    def shells_explicit(n, folder):
        dt = explicit_dt(n, folder)
        return measure(n, dt, "explicit", folder, f"N = {n}, dFo = {dt * fo_scale:.3g} (0.9 of the limit)", 1.0 / n)

    def shells_implicit_same_dt(n, folder):
        dt = explicit_dt(n, folder)
        return measure(n, dt, "implicit", folder, f"N = {n}, dFo = {dt * fo_scale:.3g} (explicit's step)", 1.0 / n)

    name = f"sphere_convection_bi{bi:g}"
    return Case(
        name=name,
        title=f"Sphere with a convective surface, Bi = {bi:g}: shells, time step, implicit and explicit",
        about=(f"One sphere (R = 10 mm, k = 10 W/m K, rho c = 1e6 J/m^3 K) from theta = 1 in a fluid with "
               f"h = {h:g} W/m^2 K (Bi = {bi:g}) to Fo = 0.2, against the eigenfunction series (200 terms). "
               f"{len(SPHERES)} identical spheres per run, far apart. Error: the largest relative error in theta "
               "of the centre node (at r = dr/2) and the surface (worst sphere) and the volume mean."),
        methods=[
            Method("implicit, N shells (dFo = 1e-5)", "shells", [5, 10, 20, 40, 80], [5, 10, 20],
                   shells_implicit, order=(1.7, 2.3),
                   order_why="second-order finite volumes in r (the time error at dFo = 1e-5 is ~5e-6)"),
            Method("implicit, dt (N = 80)", "dt", [1.6e-2, 8e-3, 4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4], [8e-3, 4e-3, 2e-3],
                   dt_implicit, order=(0.7, 1.3), order_why="backward Euler is first order in dt"),
            Method("explicit, N shells at 0.9 of its stability limit", "shells", [5, 10, 20, 40, 80, 160], [5, 10, 20],
                   shells_explicit, order=(1.7, 2.3),
                   order_why="dt ~ dr^2 at the limit: both errors are second order in dr"),
            Method("implicit, N shells at the explicit run's dt", "shells", [5, 10, 20, 40, 80, 160], [],
                   shells_implicit_same_dt, order=(1.7, 2.3),
                   order_why="dt ~ dr^2: both errors are second order in dr"),
        ])
