"""Deck pieces shared by the study's cases.

Each single-particle (or single-pair) case is run as many identical, non-touching copies
on a lattice, so that a run's wall time measures the stepping work rather than timer noise
(a single particle steps in microseconds); every copy is measured and the worst copy's
error is reported.
"""


def lattice(spacing, per_side):
    """Centres of a per_side^3 cubic lattice around the origin, in a fixed order."""
    offs = [(i - (per_side - 1) / 2) * spacing for i in range(per_side)]
    return [(x, y, z) for x in offs for y in offs for z in offs]


def vec(v):
    return "(" + ",".join(repr(float(c)) for c in v) + ")"


def particle(template, pos, velocity=None, fixed=False):
    line = f"create_particle template {template} position {vec(pos)}"
    if velocity is not None:
        line += f" velocity {vec(velocity)}"
    if fixed:
        line += " fixed yes"
    return line


def domain(points, margin):
    """simulation_domain line for a box holding every point with this margin."""
    lo = [min(p[i] for p in points) - margin for i in range(3)]
    hi = [max(p[i] for p in points) + margin for i in range(3)]
    return f"simulation_domain low {vec(lo)} high {vec(hi)}"
