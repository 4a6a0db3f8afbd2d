"""Melting cases (tests/verify/test_melting.cpp): closed forms and conservation.

shell_melting_flux: a fixed ice sphere (R0 = 10 mm) at Tmelt in a fluid 10 K warmer with
h = 1 kW/m^2 K: the surface stays at Tmelt, so the flux q = 10 kW/m^2 is constant and the
radius falls linearly, dr/dt = -q/(rho L) (melted after 306.3 s). Checkpoints at t_m/2 and
0.9 t_m give r; the error is the larger relative error of the two.
uniform_melting_source: a fixed ice sphere at Tmelt with a 50 W source: m = m0 - Q t/L
exactly (checkpoint at 2 s).
melting_bed_energy: an insulated bed (adiabatic floor, no fluid) of ice beads, part of it
superheated, part heated by sources strong enough to melt beads away entirely; the energy
and mass books must close at round-off whatever the time step (worst |energy_error| over
the log, 1 row per ms).
"""
import math
from string import Template

import analytic
import decks
import meltrun
from study import Case, Method

RHO, K, CP, L, TM = 917.0, 2.2, 2100.0, 334e3, 273.15
BALLS = decks.lattice(0.03, 5)  # 125 fixed copies, 30 mm apart
BODIES = "\n".join(decks.particle("s", p, fixed=True) for p in BALLS)
DOMAIN = decks.domain(BALLS, 0.02)

BALL = Template("""\
# One fixed ice sphere melting (scripts/verify, cases_melt.py)
$domain
materials {ice}
material_properties ice density 917 youngsModulus 1e-3 poissonsRatio 0.3 coefficientRestitution 0.5 &
    coefficientFriction 0.5 thermalConductivity 2.2 thermalCapacity 2100 latentHeat 334000 Tmelt 273.15
enable_heat_transfer initial_particle_temperature 273.15 $model
enable_particle_melting minimum_radius 1e-5
particle_template id s material ice radius $R
$bodies
$heat
simulation_timestep $dt
write_to_terminal_timestep 1e9
status_style {time,step,particles,id_heat.energy_error}
$run
""")

BED = Template("""\
# Insulated melting bed (scripts/verify, cases_melt.py): no heated wall, no fluid.
simulation_domain low (0,0,0) high (0.012,0.012,0.02)
boundary_conditions x periodic y periodic z fixed
materials {ice}
material_properties ice density 917 youngsModulus 5e6 poissonsRatio 0.3 coefficientRestitution 0.3 &
    coefficientFriction 0.5 thermalConductivity 2.2 thermalCapacity 2100 latentHeat 334000 Tmelt 273.15
particle_contact_model normal hertz tangential history
wall_contact_model normal hertz tangential history
enable_heat_transfer initial_particle_temperature 263.15 id heat $model
enable_particle_melting minimum_volume 1e-11
primitive_wall id floor material ice type plane normal_axis z offset 0
particle_template id b material ice radius 0.001
particle_distribution id d templates {b} fractions {1}
region id fill type block low (0,0,0) high (0.012,0.012,0.02)
insertion mode pack region fill particle_distribution d target_particle_count 150 seed 3
region id hot type block low (0,0,0.012) high (0.012,0.012,0.02)
region id src type block low (0,0,0) high (0.012,0.012,0.004)
set particle_property temperature 303.15 region hot
set particle_property heat_source 50 region src
enable_gravity
simulation_timestep $dt
write_to_terminal_timestep 1e-3
status_style {time,step,particles,id_heat.molten_mass,id_heat.removed_mass,id_heat.energy_error,id_heat.mass_error,wall_s}
simulate time 0.04
""")


ENERGY = ("energy_error", 1e-10, "the melting tests' energy tolerance")


def make_shell_flux(binary):
    R0, h, dT = 0.010, 1000.0, 10.0
    q = h * dT
    tm = RHO * L * R0 / q
    heat = f"enable_cfd_coupling fluid_temperature {TM + dT!r} heat_transfer_coefficient {h!r}"

    def measure(n, dt, folder, setting, hres):
        run_text = f"simulate time {tm / 2!r}\nwrite_restart a.h5\nsimulate time {0.4 * tm!r}\nwrite_restart b.h5\n"
        text = BALL.substitute(domain=DOMAIN, bodies=BODIES, model=f"internal_temperature_model shell number_of_shells {n}",
                               R=R0, heat=heat, dt=repr(dt), run=run_text)
        run = meltrun.run_deck(binary, text, folder)
        out = dict(setting=setting, dt=dt, shells=n, h=hres, **run.costs())
        for key, name in (("err_half", "a.h5"), ("err_0.9", "b.h5")):
            c = run.checkpoint(name)
            want = analytic.melting_radius(R0, q, RHO, L, c["step"] * dt)
            out[key] = max(abs(c["radius"] / want - 1))
        out["error"] = max(out["err_half"], out["err_0.9"])
        out["energy_error"] = max(abs(r["id_heat.energy_error"]) for r in run.rows)
        return out

    return Case(
        name="shell_melting_flux",
        title="Shell-model melting under constant surface flux: shells and time step",
        about=(f"Ice sphere (R0 = 10 mm) at Tmelt, q = h (Tf - Tmelt) = {q:g} W/m^2: linear radius law "
               f"dr/dt = -q/(rho L), melted after t_m = {tm:.2f} s. {len(BALLS)} identical spheres per run. "
               "Error: the larger relative radius error at t_m/2 (r = R0/2) and at 0.9 t_m (r = R0/10), worst sphere. "
               "The spheres start at Tmelt, so their cores never leave it and no heat conducts inward: the "
               "shell count cannot change the answer (the study checks that the error is the same for every N), "
               "and what remains is the time error of the mass update."),
        methods=[
            Method("N shells (dt = 0.1 s)", "shells", [5, 10, 20, 40], [5, 20],
                   lambda n, f: measure(n, 0.1, f, f"N = {n}, dt = 0.1 s", 1.0 / n),
                   order=(-0.05, 0.05),
                   order_why="the core stays at Tmelt, so the shell count cannot change the answer", also=[ENERGY]),
            Method("dt (N = 20)", "dt", [1.0, 0.3, 0.1, 0.03, 0.01, 0.003], [1.0, 0.3, 0.1],
                   lambda dt, f: measure(20, dt, f, f"N = 20, dt = {dt:g} s", dt),
                   order=(0.9, 1.1), order_why="the mass update is forward Euler with the start-of-step area",
                   also=[ENERGY]),
        ])


def make_uniform_source(binary):
    R0, Q, T = 0.005, 50.0, 2.0
    m0 = RHO * 4.0 / 3.0 * math.pi * R0 ** 3

    def point(dt, folder):
        text = BALL.substitute(domain=DOMAIN, bodies=BODIES, model="", R=R0, heat=f"set particle_property heat_source {Q!r}",
                               dt=repr(dt), run=f"simulate time {T!r}\nwrite_restart final.h5\n")
        run = meltrun.run_deck(binary, text, folder)
        c = run.checkpoint("final.h5")
        want = m0 - Q * c["step"] * dt / L
        return dict(setting=f"dt = {dt:g} s", dt=dt, h=dt, error=max(abs(c["mass"] - want)) / m0,
                    **run.costs(),
                    energy_error=abs(run.rows[-1]["id_heat.energy_error"]))

    return Case(
        name="uniform_melting_source",
        title="Uniform-model melting with a heat source (exact) against the time step",
        about=("Ice sphere (R = 5 mm, m0 = 0.48 g) at Tmelt with a 50 W source: m(t) = m0 - Q t / L exactly; "
               f"error |m(2 s) - m0 + Q t / L| / m0 from the checkpoint, worst of {len(BALLS)} spheres. "
               "Round-off at every dt."),
        methods=[Method("uniform model", "dt", [0.1, 0.01, 1e-3, 1e-4], [0.1, 1e-3], point,
                        max_error=1e-12, error_why="the update is exact; only round-off remains", also=[ENERGY])])


# Mass: the melting issue closes mass to 1e-12 on one particle; over 16,000 steps of a
# 150-bead bed the round-off reaches ~7e-13, so 1e-11 (still round-off, far from any leak).
MASS = ("mass_error", 1e-11, "mass books close to round-off")


def make_bed_energy(binary):
    def point(model, dt, folder):
        run = meltrun.run_deck(binary, BED.substitute(model=model, dt=repr(dt)), folder)
        last = run.rows[-1]
        return dict(setting=f"dt = {dt:g} s", dt=dt, h=dt, **run.costs(),
                    error=max(abs(r["id_heat.energy_error"]) for r in run.rows),
                    mass_error=max(abs(r["id_heat.mass_error"]) for r in run.rows),
                    particles_left=int(last["particles"]), molten_mass=last["id_heat.molten_mass"],
                    removed_mass=last["id_heat.removed_mass"])

    full = [2e-5, 1e-5, 5e-6, 2.5e-6]
    quick = [2e-5, 1e-5]
    shell = "internal_temperature_model shell number_of_shells 5"
    return Case(
        name="melting_bed_energy",
        title="Energy conservation of an insulated melting bed against the time step",
        about=("150 ice beads (r = 1 mm) settle on an adiabatic floor, periodic sides, no fluid; the top "
               "third starts 30 K above Tmelt, the rest 10 K below, and the bottom layer carries 50 W "
               "sources that melt beads away. Error: worst |energy_error| over the log (1 row per ms, "
               "0.04 s); mass_error alongside."),
        methods=[
            Method("uniform model", "dt", full, quick, lambda dt, f: point("", dt, f),
                   max_error=1e-10, error_why="the melting tests' energy tolerance", also=[MASS]),
            Method("shell model, 5 shells implicit", "dt", full, quick, lambda dt, f: point(shell, dt, f),
                   max_error=1e-10, error_why="the melting tests' energy tolerance", also=[MASS]),
        ])
