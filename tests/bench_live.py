#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Live mode's figures, run by hand: the frame rate one client receives from
# /stream.mjpg, the latency from a command (a slider's `set`) to the first
# frame that shows the world after it (the X-Sim-Time of each part), and the
# CPU the server uses (of one core, from /proc) with one and with three
# clients watching.
#
#   python3 tests/bench_live.py build/amphibox [SECONDS]
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request


class Client(threading.Thread):
    """Reads the MJPEG stream, keeping (wall time, sim time) of each part."""

    def __init__(self, url):
        super().__init__(daemon=True)
        self.url = url
        self.parts = []
        self.stop = False

    def run(self):
        with urllib.request.urlopen(self.url, timeout=10) as r:
            while not self.stop:
                line = r.readline()
                if not line:
                    break
                if line.startswith(b"Content-Length:"):
                    n = int(line.split(b":")[1])
                elif line.startswith(b"X-Sim-Time:"):
                    t = float(line.split(b":")[1])
                elif line == b"\r\n" and "n" in locals():
                    r.read(n + 2)
                    self.parts.append((time.monotonic(), t))
                    del n


def cpu_seconds(pid):
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def main():
    exe = os.path.abspath(sys.argv[1])
    secs = float(sys.argv[2]) if len(sys.argv) > 2 else 5.0
    work = tempfile.mkdtemp(prefix="amph-bench-live-")
    srv = subprocess.Popen([exe, "-c", "live start 0", "-i"], cwd=work, stdin=subprocess.PIPE,
                           stdout=subprocess.PIPE, text=True)
    m = re.search(r"(http://127\.0\.0\.1:\d+/)\?token=([0-9a-f]+)", srv.stdout.readline())
    base, tok = m.group(1), m.group(2)
    stream = base + "stream.mjpg?token=" + tok

    def post(cmd):
        req = urllib.request.Request(base + "api/cmd?token=" + tok, data=cmd.encode(), method="POST")
        with urllib.request.urlopen(req, timeout=10) as r:
            return json.loads(r.read())

    try:
        time.sleep(1.0)
        clients = [Client(stream)]
        clients[0].start()
        time.sleep(1.0)
        n0, c0, w0 = len(clients[0].parts), cpu_seconds(srv.pid), time.monotonic()
        time.sleep(secs)
        n1, c1, w1 = len(clients[0].parts), cpu_seconds(srv.pid), time.monotonic()
        print("one client:    %.1f frames/s received, server CPU %.0f %% of one core" %
              ((n1 - n0) / (w1 - w0), 100 * (c1 - c0) / (w1 - w0)))
        lat = []
        for k in range(8):
            t_send = time.monotonic()
            ans = post("set motor.omega %d" % (20 + k))
            t_sim = ans["t"]
            seen = None
            while seen is None and time.monotonic() - t_send < 3.0:
                for wall, t in list(clients[0].parts):
                    if wall >= t_send and t > t_sim:
                        seen = wall
                        break
                time.sleep(0.002)
            if seen:
                lat.append(seen - t_send)
            time.sleep(0.3)
        print("command to the first frame after it: median %.0f ms, worst %.0f ms (%d tries)" %
              (1e3 * statistics.median(lat), 1e3 * max(lat), len(lat)))
        for _ in range(2):
            c = Client(stream)
            c.start()
            clients.append(c)
        time.sleep(1.0)
        ns = [len(c.parts) for c in clients]
        c0, w0 = cpu_seconds(srv.pid), time.monotonic()
        time.sleep(secs)
        rates = [(len(c.parts) - n) / (time.monotonic() - w0) for c, n in zip(clients, ns)]
        c1, w1 = cpu_seconds(srv.pid), time.monotonic()
        print("three clients: %s frames/s received, server CPU %.0f %% of one core" %
              (" ".join("%.1f" % r for r in rates), 100 * (c1 - c0) / (w1 - w0)))
        with urllib.request.urlopen(base + "api/state?token=" + tok, timeout=5) as r:
            st = json.loads(r.read())
        print("server: %.1f frames/s drawn, simulated time at %.3f x real time, %dx%d" %
              (st["fps"], st["sim_rate"], st["width"], st["height"]))
    finally:
        for c in clients:
            c.stop = True
        srv.stdin.write("live stop\nquit\n")
        srv.stdin.flush()
        srv.wait(timeout=20)


if __name__ == "__main__":
    main()
