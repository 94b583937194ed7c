#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""How the walking speed's peak moves with the parameters the paper does not
give, and a calibration of the peak to the paper's 38 rad/s.

On the bank (robot.start ground, the legged robot), the speed against the
motor's, 32 to 54 rad/s by 1, each point the mean over eight start angles of
the eccentric (the gait is chaotic), each run settling 10 s and measured over
20 s, as assets/scripts/ground_sweep.amph. The peak's location is the top of
the parabola through the highest mean and its two neighbours; its height is
that parabola's value there. Then each parameter alone is halved and doubled
(the paper's Figure 12 puts the measured peak near 38 rad/s; the model's lies
higher), and the two whose halving or doubling moves the peak's location
most toward 38 rad/s are fitted, within a
factor of four of their values, so that it lies at 38 rad/s (NLopt's COBYLA,
on the logarithms of the two, from the better of their halvings and
doublings: the peak's location jumps where two humps of the curve trade
places, and a local search from the defaults stalls between them). The fit is a calibration to one number of the
paper, reported, not made the default.

    PYTHONPATH=build/python python3 assets/python/ground_sensitivity.py [OUT.csv]

Prints the table (Markdown) and the fit, and writes every point's peak to
OUT.csv (default out/ground_sensitivity.csv). About 3 CPU-minutes.
"""
import math
import os
import sys
import time

import nlopt
import numpy as np

import amphibox

OMEGA = np.arange(32.0, 54.5, 1.0)
ANGLES = [k * math.pi / 4.0 for k in range(8)]
TARGET = 38.0  # rad/s, the paper's Figure 12

# the parameters the paper does not give (and the feet's mass, Table 1's
# lumped value), each halved and doubled
PARAMS = [
    "ground.stiffness",
    "ground.damping",
    "ground.presliding",
    "world.friction",
    "robot.k_theta",
    "robot.c_theta",
    "foot.m",
]


def base():
    sim = amphibox.Sim()
    sim.set("robot.start", "ground")
    sim.set("robot.rigid", 0)
    sim.set("world.bank", 10.0)
    sim.set("robot.x0", 10.5)
    return sim


def peak(sim):
    """(location rad/s, height BL/s, its standard error, rows not ok)."""
    rows = amphibox.sweep({"motor.omega": OMEGA, "rotor.angle0": ANGLES}, settle=10, measure=20, base=sim)
    v = rows["speed[BL/s]"].reshape(len(OMEGA), len(ANGLES))
    bad = int(np.count_nonzero(rows["status"] != "ok"))
    mean = np.nanmean(v, axis=1)
    se = np.nanstd(v, axis=1, ddof=1) / np.sqrt(np.sum(np.isfinite(v), axis=1))
    k = int(np.nanargmax(mean))
    if 0 < k < len(OMEGA) - 1:
        y0, y1, y2 = mean[k - 1], mean[k], mean[k + 1]
        d = y0 - 2.0 * y1 + y2
        u = 0.5 * (y0 - y2) / d if d < 0.0 else 0.0
        loc = OMEGA[k] + u * (OMEGA[1] - OMEGA[0])
        height = y1 - 0.25 * (y0 - y2) * u
    else:  # at an end of the range: no parabola
        loc, height = OMEGA[k], mean[k]
    return float(loc), float(height), float(se[k]), bad


def at_end(loc):
    return loc <= OMEGA[0] or loc >= OMEGA[-1]


def where(loc):
    """A peak's location as the table gives it: at an end of the range, as a bound."""
    if loc >= OMEGA[-1]:
        return ">= %.0f" % OMEGA[-1]
    if loc <= OMEGA[0]:
        return "<= %.0f" % OMEGA[0]
    return "%.1f" % loc


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("out", "ground_sensitivity.csv")
    t0 = time.perf_counter()
    ref = base()
    p0 = peak(ref)
    rows = [("(default)", "", 1.0, *p0)]
    print("| parameter | default | x 0.5: peak at (rad/s), height (BL/s) | x 2: peak at, height |")
    print("|---|---|---|---|")
    print("| (none) | | %.1f, %.3f | |" % (p0[0], p0[1]))
    moves = {}
    for name in PARAMS:
        v0 = ref.get(name)
        cells = []
        for f in (0.5, 2.0):
            sim = base()
            sim.set(name, v0 * f)
            p = peak(sim)
            rows.append((name, v0, f, *p))
            cells.append(p)
        # how far halving or doubling it moves the peak toward the paper's
        # (a peak at the range's end is no location: left out)
        toward = [math.copysign(1.0, TARGET - p0[0]) * (c[0] - p0[0]) for c in cells if not at_end(c[0])]
        moves[name] = max(toward) if toward else -math.inf
        print("| `%s` | %.3g | %s, %.3f | %s, %.3f |"
              % (name, v0, where(cells[0][0]), cells[0][1], where(cells[1][0]), cells[1][1]))
    # the two whose halving or doubling moves the location most toward 38
    two = sorted(PARAMS, key=lambda n: -moves[n])[:2]
    v0 = [ref.get(n) for n in two]
    print("most sensitive toward %g rad/s: %s (%.1f rad/s), %s (%.1f)"
          % (TARGET, two[0], moves[two[0]], two[1], moves[two[1]]))
    evals = []

    def objective(x, grad):
        sim = base()
        for n, v, lx in zip(two, v0, x):
            sim.set(n, v * math.exp(lx))
        p = peak(sim)
        evals.append((*[v * math.exp(lx) for v, lx in zip(v0, x)], *p))
        return (p[0] - TARGET) ** 2

    opt = nlopt.opt(nlopt.LN_COBYLA, 2)
    opt.set_lower_bounds([-math.log(4.0)] * 2)
    opt.set_upper_bounds([math.log(4.0)] * 2)
    opt.set_min_objective(objective)
    opt.set_initial_step([0.5, 0.5])
    opt.set_stopval(0.25 ** 2)  # within a quarter of a rad/s
    opt.set_maxeval(30)
    # the peak's location jumps where two humps of the curve trade places
    # (doubling the foam's stiffness moves it to 38 rad/s, times 1.65 to
    # 46): a local search from the defaults stalls between them, so it
    # starts from the halving or doubling of the two nearest the target
    start = min(((i, f) for i in range(2) for f in (0.5, 2.0)),
                key=lambda c: abs(next(r[3] for r in rows if r[0] == two[c[0]] and r[2] == c[1]) - TARGET))
    x0 = [0.0, 0.0]
    x0[start[0]] = math.log(start[1])
    print("fit: from %s x %g" % (two[start[0]], start[1]))
    x = opt.optimize(x0)
    best = min(evals, key=lambda e: (e[2] - TARGET) ** 2)
    print(
        "fit (NLopt COBYLA, %d evaluations): %s = %.4g, %s = %.4g: peak at %.2f rad/s, %.3f BL/s (default: %.2f, %.3f)"
        % (len(evals), two[0], best[0], two[1], best[1], best[2], best[3], p0[0], p0[1])
    )
    del x
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    tmp = out + ".part"
    with open(tmp, "w") as f:
        f.write("parameter,default,factor,peak_omega[rad/s],peak_speed[BL/s],peak_se[BL/s],not_ok\n")
        for r in rows:
            f.write("%s,%s,%g,%.4f,%.5f,%.5f,%d\n" % r)
        for e in evals:
            f.write("fit:%s=%.6g;%s=%.6g,,,%.4f,%.5f,%.5f,%d\n" % (two[0], e[0], two[1], e[1], e[2], e[3], e[4], e[5]))
    os.replace(tmp, out)
    print("wrote %s (%.0f s wall)" % (out, time.perf_counter() - t0))


if __name__ == "__main__":
    main()
