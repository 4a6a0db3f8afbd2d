"""Hertz impact against Hertz theory, as a function of the time step.

Two steel spheres (R = 5 mm, E = 200 GPa, nu = 0.3, rho = 7800; tests/verify/test_impact.cpp)
approach head-on at 1 m/s from a 1 um gap (or one sphere meets a steel wall), so they touch at t0 = 1 us exactly (free flight
is exact for the integrator). After they part, they fly freely again, so the end of the
contact follows from the final checkpoint without logging every step:
  t_end = T - (|x2 - x1| - 2R) / v_out,   contact time = t_end - t0,
with v_out the relative speed at T. Contact time at e = 1 is compared with Hertz's exact
value; restitution v_out / v_in at e = 0.9 with the input.
"""
import math
from string import Template

import analytic
import decks
import meltrun
from study import Case, Method

R, E, NU, RHO, V = 0.005, 2e11, 0.3, 7800.0, 1.0
GAP = 1e-6
X0 = R + GAP / 2  # pair: centres at -X0 and X0, closing at V

DECK = Template("""\
# Head-on impact of two steel spheres (scripts/verify, cases_contact.py)
$domain
boundary_conditions x fixed y fixed z fixed
materials {steel}
material_properties steel density $rho youngsModulus $E poissonsRatio $nu &
    coefficientRestitution $e coefficientFriction 0.3
particle_contact_model normal hertz tangential history
wall_contact_model normal hertz tangential history
particle_template id ball material steel radius $R
$bodies
simulation_timestep $dt
write_to_terminal_timestep 1
simulate time 6e-5
write_restart final.h5
""")


# COPIES pairs on a lattice (pair k = ids 2k+1, 2k+2), centres at c -/+ X0 along x.
PAIRS = [((cx - X0, cy, cz), (cx + X0, cy, cz)) for cx, cy, cz in decks.lattice(0.03, 10)]
PAIR = "\n".join(decks.particle("ball", a, (V / 2, 0, 0)) + "\n" + decks.particle("ball", b, (-V / 2, 0, 0))
                 for a, b in PAIRS)
# A wall of the sphere's own material (E* = E / (2 (1 - nu^2)), m* = m, R* = R); as many
# spheres in one layer above it.
WALL_Z = 0.0
ONWALL = [(x, y, WALL_Z + R + GAP) for x, y, _ in decks.lattice(0.015, 30)[::30]]
WALL = (f"primitive_wall id floor material steel type plane normal_axis z offset {WALL_Z!r}\n" +
        "\n".join(decks.particle("ball", p, (0, 0, -V)) for p in ONWALL))


def theory(wall):
    m = RHO * 4.0 / 3.0 * math.pi * R ** 3
    estar = E / (2 * (1 - NU * NU))
    return analytic.hertz_contact_time(m, R, estar, V) if wall else analytic.hertz_contact_time(m / 2, R / 2, estar, V)


def impact(e, dt, folder, binary, wall=False):
    """Returns the run and, per copy, the contact time and the restitution."""
    centres = ONWALL + [(0, 0, WALL_Z)] if wall else [p for pair in PAIRS for p in pair]
    text = DECK.substitute(domain=decks.domain(centres, 0.02), rho=RHO, E=E, nu=NU, e=e, R=R,
                           bodies=WALL if wall else PAIR, dt=repr(dt))
    run = meltrun.run_deck(binary, text, folder)
    c = run.checkpoint("final.h5")
    x, v = c["x"], c["v"]
    t = c["step"] * dt
    out = []
    if wall:
        for k, p in enumerate(ONWALL):
            gap, vout = x[k, 2] - WALL_Z - R, v[k, 2]
            out.append((t - gap / vout - (p[2] - WALL_Z - R) / V, vout / V))
    else:
        for k, (a, b) in enumerate(PAIRS):
            gap, vout = x[2 * k + 1, 0] - x[2 * k, 0] - 2 * R, v[2 * k + 1, 0] - v[2 * k, 0]
            out.append((t - gap / vout - (b[0] - a[0] - 2 * R) / V, vout / V))
    return run, [o[0] for o in out], [o[1] for o in out]


def make(binary):
    tc, tcw = theory(False), theory(True)
    m = RHO * 4.0 / 3.0 * math.pi * R ** 3
    overlap_ratio = analytic.hertz_overlap_max(m / 2, R / 2, E / (2 * (1 - NU * NU)), V) / R
    done = {}

    def cached(e, dt, folder, wall=False):
        """One run per (e, dt, wall): the overlap line reads the contact-time runs' summary.json."""
        key = (e, dt, wall)
        if key not in done:
            done[key] = impact(e, dt, folder, binary, wall)
        return done[key]

    def contact_time(n, folder, wall=False):
        ref = tcw if wall else tc
        dt = ref / n
        run, got, _ = cached(1.0, dt, folder, wall)
        worst = max(got, key=lambda g: abs(g / ref - 1))
        return {"setting": f"dt = t_c/{n} = {dt:.3g} s", "dt": dt, "h": dt, "error": abs(worst / ref - 1),
                "value": worst, "reference": ref, "copies": len(got), **run.costs()}

    def overlap(n, folder):
        dt = tc / n
        run, _, _ = cached(1.0, dt, folder)
        got = float(run.summary["max_overlap_ratio"])
        return {"setting": f"dt = t_c/{n} = {dt:.3g} s", "dt": dt, "h": dt, "error": abs(got / overlap_ratio - 1),
                "value": got, "reference": overlap_ratio, "copies": len(PAIRS), **run.costs()}

    def restitution(n, folder):
        dt = tc / n
        run, _, got = impact(0.9, dt, folder, binary)
        worst = max(got, key=lambda g: abs(g / 0.9 - 1))
        return {"setting": f"dt = t_c/{n} = {dt:.3g} s", "dt": dt, "h": dt, "error": abs(worst / 0.9 - 1),
                "value": worst, "reference": 0.9, "copies": len(got), **run.costs()}

    full = [16, 32, 64, 128, 256, 512, 1024, 2048, 4096]
    quick = [16, 32, 64, 128]
    return Case(
        name="hertz_impact",
        one_quantity=False,
        title="Hertz impact: contact time, overlap and restitution against the time step",
        about=(f"Two steel spheres (R = 5 mm, E = 200 GPa, nu = 0.3) meet head-on at 1 m/s "
               f"({len(PAIRS)} pairs per run, far apart; {len(ONWALL)} spheres on the wall; the worst copy counts). "
               "Contact time at e = 1 against Hertz's exact t_c = 2 (delta_max / v) (2/5) B(2/5, 1/2) "
               f"= {tc * 1e6:.4f} us ({tcw * 1e6:.4f} us on a wall of the same steel); restitution at e = 0.9 "
               "against the input; maximum overlap at e = 1 (summary.json's max_overlap_ratio, the worst "
               f"over the run and the copies) against delta_max / R = {overlap_ratio:.5g}. "
               "The contact's end is read from the final checkpoint (free flight after separation), "
               "so no per-step logging inflates the wall time."),
        methods=[
            Method("contact time, e = 1 (velocity Verlet)", "dt", full, quick, contact_time,
                   order=(1.7, 2.3), order_why="velocity Verlet is second order in dt",
                   finest_error=1e-3, error_why="the finest rung resolves t_c with >= 128 steps"),
            Method("contact time, sphere on a wall, e = 1", "dt", full, [],
                   lambda n, f: contact_time(n, f, wall=True),
                   order=(1.7, 2.3), order_why="velocity Verlet is second order in dt",
                   finest_error=1e-3, error_why="the finest rung resolves t_c with >= 128 steps"),
            Method("maximum overlap, e = 1 (same runs as the contact time)", "dt", full, quick, overlap,
                   order=(1.5, 3.0),
                   order_why="second order, but the peak is sampled at steps: its O(dt^2) coefficient "
                             "depends on where the steps fall, so the fitted slope scatters",
                   finest_error=1e-3, error_why="the finest rung resolves t_c with >= 128 steps"),
            Method("restitution, e = 0.9 (velocity Verlet)", "dt", full, quick, restitution,
                   max_error=1e-3,
                   error_why="the damping law gives e exactly in continuous time; with >= 16 steps per "
                             "contact the discrete error stays below 0.1 %. The separation is not smooth "
                             "(damping ~ delta^(1/4)), so the error depends on where the last step falls "
                             "and no clean order is expected"),
        ])
