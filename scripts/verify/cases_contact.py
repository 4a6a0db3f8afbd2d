"""Hertz impact against Hertz theory, as a function of the time step.

Two steel spheres (R = 5 mm, E = 200 GPa, nu = 0.3, rho = 7800; tests/verify/test_impact.cpp)
approach head-on at 1 m/s from a 1 um gap, so they touch at t0 = 1 us exactly (free flight
is exact for the integrator). After they part, they fly freely again, so the end of the
contact follows from the final checkpoint without logging every step:
  t_end = T - (|x2 - x1| - 2R) / v_out,   contact time = t_end - t0,
with v_out the relative speed at T. Contact time at e = 1 is compared with Hertz's exact
value; restitution v_out / v_in at e = 0.9 with the input.
"""
import math
from string import Template

import analytic
import meltrun
from study import Case, Method

R, E, NU, RHO, V = 0.005, 2e11, 0.3, 7800.0, 1.0
GAP = 1e-6
X0 = R + GAP / 2

DECK = Template("""\
# Head-on impact of two steel spheres (scripts/verify, cases_contact.py)
simulation_domain low (-0.02,-0.02,-0.02) high (0.02,0.02,0.02)
boundary_conditions x fixed y fixed z fixed
materials {steel}
material_properties steel density $rho youngsModulus $E poissonsRatio $nu &
    coefficientRestitution $e coefficientFriction 0.3
particle_contact_model normal hertz tangential history
particle_template id ball material steel radius $R
create_particle template ball position (-$x0,0,0) velocity ($vh,0,0)
create_particle template ball position ($x0,0,0) velocity (-$vh,0,0)
simulation_timestep $dt
write_to_terminal_timestep 1
simulate time 6e-5
write_restart final.h5
""")


def theory():
    m = RHO * 4.0 / 3.0 * math.pi * R ** 3
    meff, reff, estar = m / 2, R / 2, E / (2 * (1 - NU * NU))
    return analytic.hertz_contact_time(meff, reff, estar, V)


def impact(e, dt, folder, binary):
    text = DECK.substitute(rho=RHO, E=E, nu=NU, e=e, R=R, x0=repr(X0), vh=V / 2, dt=repr(dt))
    run = meltrun.run_deck(binary, text, folder)
    c = run.checkpoint("final.h5")
    x, v = c["x"], c["v"]
    gap = x[1, 0] - x[0, 0] - 2 * R
    vout = v[1, 0] - v[0, 0]
    t = c["step"] * dt
    t0 = (2 * X0 - 2 * R) / V
    return run, t - gap / vout - t0, vout / V


def make(binary):
    tc = theory()

    def contact_time(n, folder):
        dt = tc / n
        run, got, _ = impact(1.0, dt, folder, binary)
        return {"setting": f"dt = t_c/{n} = {dt:.3g} s", "dt": dt, "h": dt, "error": abs(got / tc - 1),
                "value": got, "reference": tc, **run.costs()}

    def restitution(n, folder):
        dt = tc / n
        run, _, got = impact(0.9, dt, folder, binary)
        return {"setting": f"dt = t_c/{n} = {dt:.3g} s", "dt": dt, "h": dt, "error": abs(got / 0.9 - 1),
                "value": got, "reference": 0.9, **run.costs()}

    full = [16, 32, 64, 128, 256, 512, 1024, 2048, 4096]
    quick = [16, 32, 64, 128]
    return Case(
        name="hertz_impact",
        title="Hertz impact: contact time and restitution against the time step",
        about=(f"Two steel spheres (R = 5 mm, E = 200 GPa, nu = 0.3) meet head-on at 1 m/s. "
               f"Contact time at e = 1 against Hertz's exact t_c = {tc * 1e6:.4f} us "
               "(2 (delta_max / v) (2/5) B(2/5, 1/2)); restitution at e = 0.9 against the input. "
               "The contact's end is read from the final checkpoint (free flight after separation), "
               "so no per-step logging inflates the wall time."),
        methods=[
            Method("contact time, e = 1 (velocity Verlet)", "dt", full, quick, contact_time,
                   order=(1.7, 2.3), order_why="velocity Verlet is second order in dt",
                   finest_error=1e-3, error_why="the finest rung resolves t_c with >= 128 steps"),
            Method("restitution, e = 0.9 (velocity Verlet)", "dt", full, quick, restitution,
                   max_error=1e-3,
                   error_why="the damping law gives e exactly in continuous time; with >= 16 steps per "
                             "contact the discrete error stays below 0.1 %. The separation is not smooth "
                             "(damping ~ delta^(1/4)), so the error depends on where the last step falls "
                             "and no clean order is expected"),
        ])
