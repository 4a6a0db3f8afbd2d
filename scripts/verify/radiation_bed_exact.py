#!/usr/bin/python3
"""The packed bed of radiation_bed_study.py solved exactly for black spheres, as a reference.

  /usr/bin/python3 scripts/verify/radiation_bed_exact.py --bed DIR/R4_eps0.8_T1200/final.h5

Independent of meltdem's radiation code: it reads only the bead positions of a run of the
study (a checkpoint), and computes the effective radiative conductivity of that bed two ways.
- Exact (black, isothermal beads): view factors by Monte Carlo from each bead's surface
  (`--rays` points uniform on the sphere, directions cosine-distributed about the normal,
  first hit among every bead within `--reach` diameters, the box periodic in x and y). For
  black spheres the view factors are the whole exchange: G_ij = sigma A (F_ij + F_ji) / 2
  (reciprocity), and the rays that meet no bead within the reach are reported (they are lost).
- The near-field model meltdem uses at max_relative_radius R (`--model-radius`): the
  unblocked sphere-to-sphere factors F = (1 - sqrt(1 - (r/d)^2)) / 2 of the pairs within R r,
  each bead's scaled by 1 / max(1, sum F), the pair by the smaller scale of its two ends, the
  grey pair factor eps_a eps_b / (1 - (1 - eps_a)(1 - eps_b) u_a u_b), u = min(1, sum F).
Both networks are linearised about the mean temperature (4 sigma T^3 per unit of T^4), the
beads within 3 d of either end held at fixed temperatures (1 and 0), the rest solved for
zero net heat; k = the heat leaving the lower layer / (A |gradient|), the gradient a straight
line fitted to the beads more than 4 d from either end. Printed as k / (4 sigma T^3 d) beside
Breitbach-Barthels at the bed's interior porosity (the study's definition).
"""
import argparse
import math
import sys

import h5py
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.linalg import spsolve

R_BEAD = 1e-3
D = 2 * R_BEAD
SIDE = 10 * D


def breitbach_barthels_factor(psi, eps):
    B = 1.25 * ((1 - psi) / psi) ** (10.0 / 9.0)
    return (1 - math.sqrt(1 - psi)) * psi + math.sqrt(1 - psi) / (2 / eps - 1) * (B + 1) / B


def neighbours(x, reach):
    """For each bead: indices, offsets (periodic in x and y) and distances of beads within reach."""
    out = []
    for i in range(len(x)):
        d = x - x[i]
        d[:, :2] -= SIDE * np.round(d[:, :2] / SIDE)
        dd = np.linalg.norm(d, axis=1)
        m = (dd <= reach) & (dd > 0)
        out.append((np.nonzero(m)[0], d[m], dd[m]))
    return out


def conductivity(x, top, pairs, G):
    """k / (4 sigma T^3 d) of the network of conductances G (m^2: per unit of 4 sigma T^3), ends held at 1 and 0."""
    n = len(x)
    z = x[:, 2]
    low, high = z < 3 * D, z > top - 3 * D
    fixed = low | high
    I, J, G = pairs[:, 0], pairs[:, 1], np.asarray(G)
    L = coo_matrix((np.concatenate([G, G, -G, -G]), (np.concatenate([I, J, I, J]), np.concatenate([I, J, J, I]))),
                   shape=(n, n)).tocsr()
    T = np.where(low, 1.0, 0.0)
    free, fx = np.nonzero(~fixed)[0], np.nonzero(fixed)[0]
    T[free] = spsolve(L[free][:, free].tocsc(), -(L[free][:, fx] @ T[fx]))
    m = ~fixed & (z > 4 * D) & (z < top - 4 * D)
    grad = np.polyfit(z[m], T[m], 1)[0]
    cross = low[I] != low[J]
    sign = np.where(low[I], 1.0, -1.0)
    flux = float(np.sum((G * sign * (T[I] - T[J]))[cross]))
    return flux / (SIDE * SIDE * abs(grad)) / D  # G per unit of 4 sigma T^3: k / (4 sigma T^3 d)


def exact_black(x, reach, rays, seed):
    nb = neighbours(x, reach + R_BEAD)
    rng = np.random.default_rng(seed)
    F, lost = {}, np.zeros(len(x))
    for i, (js, d, _) in enumerate(nb):
        nrm = rng.normal(size=(rays, 3))
        nrm /= np.linalg.norm(nrm, axis=1)[:, None]
        u1, u2 = rng.random(rays), 2 * math.pi * rng.random(rays)
        a = np.where(np.abs(nrm[:, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]])
        t1 = np.cross(nrm, a)
        t1 /= np.linalg.norm(t1, axis=1)[:, None]
        t2 = np.cross(nrm, t1)
        s = np.sqrt(u1)
        dirs = (s * np.cos(u2))[:, None] * t1 + (s * np.sin(u2))[:, None] * t2 + np.sqrt(1 - u1)[:, None] * nrm
        c = d[None, :, :] - R_BEAD * nrm[:, None, :]  # bead centres seen from each ray's origin
        b = np.einsum("nk,nmk->nm", dirs, c)
        disc = b * b - (np.einsum("nmk,nmk->nm", c, c) - R_BEAD * R_BEAD)
        t = np.where((disc > 0) & (b > 0), b - np.sqrt(np.maximum(disc, 0)), np.inf)
        k = np.argmin(t, axis=1)
        hit = np.isfinite(t[np.arange(rays), k])
        lost[i] = 1 - hit.mean()
        for j, cnt in zip(js, np.bincount(k[hit], minlength=len(js))):
            if cnt:
                F[(i, int(j))] = cnt / rays
    sym = {}
    for (i, j), v in F.items():
        key = (min(i, j), max(i, j))
        sym[key] = sym.get(key, 0.0) + 0.5 * v
    pairs = np.array(list(sym.keys()))
    A = 4 * math.pi * R_BEAD ** 2
    return pairs, [A * v for v in sym.values()], lost


def model(x, R, eps):
    nb = neighbours(x, R * R_BEAD)
    F = [0.5 * (1 - np.sqrt(1 - (R_BEAD / dd) ** 2)) for _, _, dd in nb]
    S = np.array([f.sum() for f in F])
    scale, fill = 1 / np.maximum(1, S), np.minimum(1, S)
    A = 4 * math.pi * R_BEAD ** 2
    pairs, G = [], []
    for i, (js, _, _) in enumerate(nb):
        for j, f in zip(js, F[i]):
            if j > i:
                g = eps * eps / (1 - (1 - eps) ** 2 * fill[i] * fill[j])
                pairs.append((i, j))
                G.append(g * A * f * min(scale[i], scale[j]))
    return np.array(pairs), G


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bed", required=True, help="a checkpoint of the study's bed (positions only are read)")
    ap.add_argument("--rays", type=int, nargs="+", default=[1000, 2000])
    ap.add_argument("--reach", type=float, nargs="+", default=[2.0, 3.0], help="in bead diameters")
    ap.add_argument("--model-radius", type=float, default=4.0)
    ap.add_argument("--seed", type=int, default=7)
    a = ap.parse_args()
    with h5py.File(a.bed, "r") as f:
        x = f["particles/x"][:].reshape(-1, 3)
    top = float(x[:, 2].max() + R_BEAD)
    z = x[:, 2]
    # Interior porosity as the study measures it: whole beads with centres 3 d from the ends.
    inner = (z > 3 * D) & (z < top - 3 * D)
    psi = 1 - np.count_nonzero(inner) * 4 / 3 * math.pi * R_BEAD ** 3 / (SIDE * SIDE * (top - 6 * D))
    bb1 = breitbach_barthels_factor(psi, 1.0)
    print(f"{len(x)} beads, porosity {psi:.3f}; Breitbach-Barthels k/(4 sigma T^3 d) = {bb1:.4f} (eps 1)")
    print("| method | reach (d) | rays per bead | lost view (interior mean) | k/(4 sigma T^3 d) | over Breitbach-Barthels |")
    print("|---|---|---|---|---|---|")
    for reach in a.reach:
        for rays in a.rays:
            pairs, G, lost = exact_black(x, reach * D, rays, a.seed)
            k = conductivity(x, top, pairs, G)
            far = (z > reach * D) & (z < top - reach * D)
            print(f"| exact, black | {reach:g} | {rays} | {lost[far].mean():.2g} | {k:.4f} | {k / bb1:.3f} |", flush=True)
    for eps in (1.0, 0.8, 0.5):
        pairs, G = model(x, a.model_radius, eps)
        k = conductivity(x, top, pairs, G)
        bb = breitbach_barthels_factor(psi, eps)
        print(f"| meltdem's near field, R {a.model_radius:g}, eps {eps:g} | {a.model_radius / 2:g} | - | - | {k:.4f} | "
              f"{k / bb:.3f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
