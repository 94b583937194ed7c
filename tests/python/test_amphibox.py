# SPDX-License-Identifier: MIT
# The Python package against the program it shares a library with: every
# call, its errors, a run's metrics, a trace and a sweep each equal to what
# the console prints or writes for the same commands (to the printed
# digits), and threads giving the same numbers.
#
#   PYTHONPATH=build/python AMPHIBOX=build/amphibox python3 -m pytest tests/python
import csv
import math
import os
import subprocess
import threading

import numpy
import pytest

import amphibox

EXE = os.environ.get("AMPHIBOX", "")
HERE = os.path.dirname(os.path.abspath(__file__))
FEET = os.path.join(HERE, "..", "..", "assets", "feet")


def console(tmp_path, commands):
    """Runs the program on commands in tmp_path; its standard output."""
    if not EXE:
        pytest.skip("AMPHIBOX (the program) not given")
    r = subprocess.run([EXE, "-c", commands], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return r.stdout


def g6(v):
    return "%.6g" % v


def g9(v):
    return "nan" if v != v else "%.9g" % v


# ---------------------------------------------------------------- parameters

def test_the_table_is_the_program_s():
    rows = {p.name: p for p in amphibox.params()}
    assert len(rows) == len(amphibox.Sim().params()) > 50
    om = rows["motor.omega"]
    assert om.unit == "rad/s" and om.kind == "real" and om.typical == (-60.0, 60.0)
    assert om.value == om.default
    assert rows["water.model"].kind == "choice" and "geometric" in rows["water.model"].choices
    # the same rows the program lists
    out = subprocess.run([EXE, "--params-md"], capture_output=True, text=True).stdout if EXE else ""
    if out:
        for name in ("motor.omega", "foot.r2", "water.model", "metrics.settle"):
            assert "`%s`" % name in out


def test_set_takes_units_choices_and_outlines():
    s = amphibox.Sim()
    s.set("foot.r2", "6mm")
    assert s.get("foot.r2") == pytest.approx(0.006, rel=1e-15)
    s.set("foot.r2", 0.007)
    assert s.get("foot.r2") == 0.007
    s.set("motor.omega", "300rpm")
    assert s.get("motor.omega") == pytest.approx(300 * 2 * math.pi / 60, rel=1e-15)
    s.set("water.model", "geometric")
    assert s.get("water.model") == "geometric"
    s.set("water.model", 0)
    assert s.get("water.model") == "paper"
    s.set("foot.front.shape", "0 -10, 6 -10, 6 10, 0 10")
    assert s.get("foot.front.shape") == "0 -10, 6 -10, 6 10, 0 10"
    assert s.get("foot.hind.shape") == "d"
    foot = os.path.join(FEET, sorted(f for f in os.listdir(FEET) if f.endswith(".foot"))[0])
    s.set("foot.hind.shape", foot)
    assert s.get("foot.hind.shape") == os.path.realpath(foot)
    with pytest.raises(amphibox.Error, match="foot.shape: the feet differ .*: get foot.front.shape or foot.hind.shape"):
        s.get("foot.shape")
    assert {p.name: p.value for p in s.params()}["foot.shape"] is None
    s.reset("foot.hind.shape")
    assert s.get("foot.hind.shape") == "d"
    s.set("foot.hind.r1", "12mm")
    with pytest.raises(amphibox.Error, match=r"foot.r1: the feet differ \(front 0.01, hind 0.012\)"):
        s.get("foot.r1")
    assert s.get("foot.front.r1") == 0.01 and s.get("foot.hind.r1") == pytest.approx(0.012, rel=1e-15)
    s.reset()
    assert s.get("foot.front.shape") == "d" and s.get("foot.r2") == 0.007
    assert s.sets() == ""
    s.set("motor.omega", 30)
    assert s.sets() == "set motor.omega 30; "


@pytest.mark.parametrize("name,value,says", [
    ("foot.r1", "3g", "foot.r1 wants m, got g (mass)"),
    ("foot.r2", -0.001, "foot.r2"),
    ("motor.omegaa", 30, "unknown parameter 'motor.omegaa'"),
    ("water.model", "wavy", "'wavy' is not one of"),
    ("foot.shape", "file", "give the outline's .foot file instead of 'file'"),
    ("foot.shape", "/no/such.foot", "cannot open foot outline '/no/such.foot'"),
    ("foot.r2", [1], "a value is a number (SI) or a string with a unit"),
])
def test_a_bad_value_raises_the_console_s_message(name, value, says):
    s = amphibox.Sim()
    with pytest.raises(amphibox.Error) as e:
        s.set(name, value)
    assert says in str(e.value)
    assert "\n" not in str(e.value)


def test_the_message_is_the_console_s(tmp_path):
    if not EXE:
        pytest.skip("AMPHIBOX not given")
    r = subprocess.run([EXE, "-c", "set foot.r1 3g"], cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode != 0
    with pytest.raises(amphibox.Error) as e:
        amphibox.Sim().set("foot.r1", "3g")
    assert r.stderr.strip().endswith(str(e.value))


# ---------------------------------------------------------------- runs

def test_metrics_are_the_console_s(tmp_path):
    s = amphibox.Sim().set("motor.omega", 30)
    with pytest.raises(amphibox.Error, match="no run yet"):
        s.metrics()
    s.run(20)
    assert s.time == pytest.approx(20.0, abs=1e-9)
    m = s.metrics()
    out = console(tmp_path, "set motor.omega 30; run 20; metrics")
    printed = {}
    for line in out.splitlines():
        w = line.split()
        if w[0] == "window":
            printed["window"] = w[1]
        elif w[0] == "periods":
            printed["periods"] = int(w[1])
        else:
            printed["%s[%s]" % (w[0], w[2])] = w[1]
    assert printed["window"] == "%s..%s" % (g6(m["window[s]"][0]), g6(m["window[s]"][1]))
    assert printed["periods"] == m["periods[-]"]
    keys = [k for k in m if k not in ("window[s]", "periods[-]")]
    assert sorted(keys) == sorted(k for k in printed if "[" in k)
    for k in keys:
        assert printed[k] == g6(m[k]), k
    # settle changed after the run: refused, as the console refuses it
    s.set("metrics.settle", 2)
    with pytest.raises(amphibox.Error, match="metrics.settle is 2 s but the last run"):
        s.metrics()


def test_a_run_goes_on_in_the_same_world_and_a_rebuild_starts_again():
    s = amphibox.Sim()
    s.run(1)
    s.set("motor.omega", 20)  # taken over between two steps
    s.run(1)
    assert s.time == pytest.approx(2.0, abs=1e-9)
    s.set("foot.r2", 0.006)  # shapes the robot: a new world
    s.run(1)
    assert s.time == pytest.approx(1.0, abs=1e-9)


def test_a_failed_run_raises_and_the_next_starts_in_a_new_world():
    s = amphibox.Sim().set("world.pool_length", 0.6)
    with pytest.raises(amphibox.Error, match="end of the pool"):
        s.run(100)
    with pytest.raises(amphibox.Error, match="no run yet"):
        s.metrics()
    s.set("world.pool_length", 10)
    s.run(0.5)
    assert s.time == pytest.approx(0.5, abs=1e-9)
    for bad in (0, -1, float("nan"), 1e-6):
        with pytest.raises(amphibox.Error):
            s.run(bad)


def test_a_trace_is_the_console_s(tmp_path):
    s = amphibox.Sim().set("motor.omega", 34)
    rows = s.trace(2, rate=50)
    console(tmp_path, "set motor.omega 34; trace tr.csv 2 rate 50")
    with open(tmp_path / "tr.csv") as f:
        lines = [l for l in f.read().splitlines() if not l.startswith("#")]
    header = lines[0].split(",")
    assert list(rows.dtype.names) == header
    assert header[:3] == ["t[s]", "com_x[m]", "com_y[m]"]
    body = list(csv.reader(lines[1:]))
    assert len(body) == len(rows) == 101
    for r, row in zip(body, rows):
        assert r[0] == "%.12g" % row[0]
        assert r[1:] == [g9(v) for v in list(row)[1:]]
    # every step: steps + 1 rows
    every = amphibox.Sim().trace(0.01)
    assert len(every) == int(round(0.01 / amphibox.Sim().get("sim.dt"))) + 1
    with pytest.raises(amphibox.Error, match="rate must be"):
        s.trace(1, rate=0)


def test_state_names_the_trace_s_columns():
    s = amphibox.Sim()
    st = s.state()
    assert list(st) == [c for c, _ in amphibox.channels()]
    assert st["t[s]"] == 0.0
    s.run(0.1)
    assert s.state()["t[s]"] == pytest.approx(0.1, abs=1e-12)


@pytest.mark.parametrize("setup", [
    [("motor.omega", "30rad/s")],
    [("water.model", "geometric"), ("foot.shape", "wedge_fwd")],
    # fallen on the floor, three of four corners in the foam (a contact that
    # read a corner it never computed gave each process its own answer)
    [("water.model", "none"), ("foot.front.shape", "0 -10, 6 -10, 6 10, 0 10")],
])
def test_script_makes_the_same_world_in_the_program(tmp_path, setup):
    s = amphibox.Sim()
    for k, v in setup:
        s.set(k, v)
    s.run(0.7)
    s.set("motor.omega", 36)  # taken over between two runs
    s.run(0.3)
    st = s.state()
    console(tmp_path, s.script() + "; trace end.csv 0.001")
    with open(tmp_path / "end.csv") as f:
        lines = [l for l in f.read().splitlines() if not l.startswith("#")]
    first = dict(zip(lines[0].split(","), lines[1].split(",")))
    assert first["t[s]"] == "%.12g" % st["t[s]"] == "1"
    for k in ("com_x[m]", "com_y[m]", "pitch[rad]", "front.x[m]", "hind.fy[N]", "rotor_angle[rad]"):
        assert first[k] == g9(st[k]), k


def test_snapshot_and_record_draw_this_world(tmp_path):
    if not EXE:
        pytest.skip("AMPHIBOX not given")
    probe = subprocess.run([EXE, "-c", "snapshot probe.png"], cwd=tmp_path, capture_output=True, text=True)
    s = amphibox.Sim().set("motor.omega", 34)
    s.run(1)
    view = {"render.width": 320, "render.height": 180}
    if "without a renderer" in probe.stderr:
        with pytest.raises(amphibox.Error, match="built without a renderer"):
            s.snapshot(str(tmp_path / "a.png"), view=view)
        return
    s.snapshot(str(tmp_path / "a.png"), view=view)
    with open(tmp_path / "a.png", "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    assert int.from_bytes(head[16:20], "big") == 320 and int.from_bytes(head[20:24], "big") == 180
    s.record(str(tmp_path / "b.mp4"), 0.5, view=view)
    assert s.time == pytest.approx(1.5, abs=1e-9)
    assert (tmp_path / "b.mp4").stat().st_size > 1000
    assert s.script() == "set motor.omega 34.0; run 1.0; run 0.5"
    with pytest.raises(amphibox.Error, match=r"\.png"):
        s.snapshot(str(tmp_path / "a.jpg"))


# ---------------------------------------------------------------- sweeps

def test_a_sweep_is_the_console_s_csv(tmp_path):
    rows = amphibox.sweep({"motor.omega": numpy.arange(20, 31, 5)}, settle=2, measure=3, threads=2)
    console(tmp_path, "sweep motor.omega 20 30 5 settle 2 measure 3 out sw.csv")
    with open(tmp_path / "sw.csv") as f:
        lines = [l for l in f.read().splitlines() if not l.startswith("#")]
    assert list(rows.dtype.names) == lines[0].split(",")
    assert rows.dtype.names[1] == "speed[m/s]" and "speed[BL/s]" in rows.dtype.names
    body = list(csv.reader(lines[1:]))
    assert len(body) == len(rows) == 3
    for r, row in zip(body, rows):
        assert r[:-1] == [g9(row[k]) for k in rows.dtype.names[:-1]]
        assert r[-1] == row["status"] == "ok"


def test_a_grid_a_list_units_and_a_base(tmp_path):
    base = amphibox.Sim().set("water.model", "geometric")
    rows = amphibox.sweep({"foot.r2": ["6mm", "7mm"], "motor.omega": [25, 35]}, settle=1, measure=2, base=base)
    assert len(rows) == 4
    assert list(rows["foot.r2[m]"]) == [0.006, 0.006, 0.007, 0.007]
    assert list(rows["motor.omega[rad/s]"]) == [25, 35, 25, 35]
    console(tmp_path, "set water.model geometric; sweep foot.r2 0.006,0.007 motor.omega 25,35 settle 1 measure 2 out g.csv")
    with open(tmp_path / "g.csv") as f:
        body = list(csv.reader([l for l in f.read().splitlines() if not l.startswith("#")][1:]))
    assert len(body) == 4
    for r, row in zip(body, rows):
        assert r[:-1] == [g9(row[k]) for k in rows.dtype.names[:-1]]


def test_threads_give_the_same_numbers():
    axes = {"motor.omega": numpy.arange(20.0, 40.0, 4.0)}
    one = amphibox.sweep(axes, settle=1, measure=2, threads=1)
    two = amphibox.sweep(axes, settle=1, measure=2, threads=2)
    assert one.tobytes() == two.tobytes()
    # Sims in Python threads, each its own world, at once
    def speed(om, out, k):
        s = amphibox.Sim().set("motor.omega", om)
        s.run(8)
        out[k] = s.metrics()["speed[m/s]"]
    alone = [0.0] * 4
    for k, om in enumerate((22, 28, 34, 40)):
        speed(om, alone, k)
    together = [0.0] * 4
    ts = [threading.Thread(target=speed, args=(om, together, k)) for k, om in enumerate((22, 28, 34, 40))]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert together == alone


def test_the_gil_is_released_while_c_runs():
    # Python code in this thread goes on while another thread's run is in C
    s = amphibox.Sim().set("motor.omega", 0)  # still: it never reaches the pool's end
    inside = threading.Event()
    done = threading.Event()

    def work():
        inside.set()
        try:
            s.run(600)  # a few tenths of a second in C
        finally:
            done.set()

    t = threading.Thread(target=work)
    t.start()
    inside.wait()
    n = 0
    while not done.is_set():
        n += 1
    t.join()
    # held, this loop could run only around the call (some 1e5 turns were
    # counted so around a libc call made holding it); released, all through
    # it (several millions)
    assert n > 1000000, n


def test_a_sweep_refused_raises():
    with pytest.raises(amphibox.Error, match="unknown parameter"):
        amphibox.sweep({"motor.omegaa": [1, 2]})
    with pytest.raises(amphibox.Error, match="robot.E does not change the simulation"):
        amphibox.sweep({"robot.E": [1e11, 2e11]}, settle=1, measure=1)
    with pytest.raises(amphibox.Error, match="measure must be"):
        amphibox.sweep({"motor.omega": [20, 30]}, settle=1, measure=0)
    with pytest.raises(amphibox.Error):
        amphibox.sweep({})
    with pytest.raises(amphibox.Error, match="foot.shape takes built-in outlines here"):
        amphibox.sweep({"foot.shape": ["d", "0 -10, 7 0, 0 10"]})
    # a built-in one by its name: the CSV's cell is its index
    rows = amphibox.sweep({"foot.shape": ["d", "wedge_fwd"]}, settle=1, measure=2, base=amphibox.Sim().set(
        "water.model", "geometric"))
    assert list(rows["foot.shape[-]"]) == [0, 3]
    # an outline of one's own: on the base
    own = amphibox.Sim().set("water.model", "geometric").set("foot.shape", "0 -10, 7 0, 0 10")
    rows = amphibox.sweep({"motor.omega": [30, 34]}, settle=1, measure=2, base=own)
    assert set(rows["status"]) == {"ok"}


# ---------------------------------------------------------------- the README

README = os.path.join(HERE, "..", "..", "README.md")


def readme_blocks(lang):
    text = open(README, encoding="utf-8").read()
    sec = text[text.index("\n## Python\n"):]
    sec = sec[: sec.index("\n## ", 5)]
    blocks, i = [], 0
    while True:
        i = sec.find("```" + lang + "\n", i)
        if i < 0:
            return sec, blocks
        j = sec.index("\n```", i + 4)
        blocks.append(sec[i + len(lang) + 4: j])
        i = j + 4


def test_the_readme_s_example_runs_and_prints_what_it_says(tmp_path, monkeypatch):
    if not EXE:
        pytest.skip("AMPHIBOX not given")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("AMPHIBOX", EXE)
    _, (code,) = readme_blocks("python")
    ns = {}
    probe = subprocess.run([EXE, "-c", "snapshot probe.png"], capture_output=True, text=True)
    if "without a renderer" in probe.stderr:
        # a build without the renderer: the still is refused with the program's reason
        with pytest.raises(amphibox.Error, match="built without a renderer"):
            exec(compile(code, "README.md", "exec"), ns)
        assert "%.4f" % ns["speed"] == "0.4977"
        return
    assert probe.returncode == 0, probe.stderr
    exec(compile(code, "README.md", "exec"), ns)
    assert "%.4f" % ns["speed"] == "0.4977"
    assert "# 0.4977:" in code
    assert len(ns["grid"]) == 2 * 21 and set(ns["grid"]["status"]) == {"ok"}
    assert ns["rows"].dtype.names[0] == "t[s]" and len(ns["rows"]) == 201
    with open(tmp_path / "out" / "now.png", "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_fig9_py_prints_the_readme_s_peak(tmp_path):
    sec, _ = readme_blocks("python")
    i = sec.index("```\nsweep: 81 points") + 4
    printed = sec[i: sec.index("\n```", i)]
    script = os.path.join(HERE, "..", "..", "assets", "python", "fig9.py")
    out = tmp_path / "fig9.png"
    env = dict(os.environ)
    r = subprocess.run([os.environ.get("PYTHON", "python3"), script, str(out)], capture_output=True, text=True,
                       env=env, timeout=300)
    assert r.returncode == 0, r.stderr
    got = r.stdout.splitlines()
    want = printed.splitlines()
    # the sweep's wall time varies; its points, its peak and the file do not
    assert got[0].split(" in ")[0] == want[0].split(" in ")[0] and got[0].endswith("(0 not ok)")
    assert got[1] == want[1]
    assert got[2] == "wrote %s" % out and want[2] == "wrote out/fig9_python.png"
    with open(out, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    mask = os.umask(0)
    os.umask(mask)
    assert os.stat(out).st_mode & 0o777 == 0o666 & ~mask
    assert os.listdir(tmp_path) == ["fig9.png"]  # no temporary file left
