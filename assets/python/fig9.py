#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Figure 9 of the paper from Python: the robot's speed on water against its
motor's speed, the same sweep as assets/scripts/demo.amph (10 to 50 rad/s by
0.5, settle 15 s, measure 15 s), drawn with matplotlib.

    PYTHONPATH=build/python python3 assets/python/fig9.py [OUT.png]

Writes OUT.png (default out/fig9_python.png) and prints the sweep's time and
its peak.
"""
import os
import sys
import tempfile
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import amphibox  # noqa: E402


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("out", "fig9_python.png")
    t0 = time.perf_counter()
    rows = amphibox.sweep({"motor.omega": np.arange(10.0, 50.25, 0.5)}, settle=15, measure=15)
    wall = time.perf_counter() - t0
    om, v = rows["motor.omega[rad/s]"], rows["speed[BL/s]"]
    ok = rows["status"] == "ok"
    print("sweep: %d points in %.2f s wall (%d not ok)" % (len(rows), wall, np.count_nonzero(~ok)))
    k = np.flatnonzero(ok)[np.argmax(v[ok])]
    print("peak: %.3f BL/s at %.1f rad/s (the paper: its main resonance at 33-35 rad/s)" % (v[k], om[k]))

    fig, ax = plt.subplots(figsize=(7, 4), dpi=150)
    ax.plot(om[ok], v[ok], "o-", ms=3, lw=1.2, color="#1f6fb4", label="amphibox, paper water model")
    ax.axvspan(33, 35, color="#f2b134", alpha=0.25, label="the paper's main resonance (33-35 rad/s)")
    ax.set_xlabel("motor.omega [rad/s]")
    ax.set_ylabel("speed [BL/s]")
    ax.set_title("Figure 9 from Python: speed on water against motor speed")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    # written whole or not at all: a temporary file in the same folder, then renamed
    folder = os.path.dirname(os.path.abspath(out))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=folder)
    try:
        with os.fdopen(fd, "wb") as f:
            fig.savefig(f, format="png")
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)  # as a plain open would make it (mkstemp's is 0600)
        os.replace(tmp, out)
    except BaseException:
        os.unlink(tmp)
        raise
    print("wrote %s" % out)


if __name__ == "__main__":
    try:
        main()
    except (amphibox.Error, OSError) as e:
        sys.exit("fig9.py: %s" % e)
