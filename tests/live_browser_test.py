#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Live mode through a real browser: amphibox serves on a free loopback port
# (its REPL reading a pipe), headless Chromium (Selenium) loads the page with
# the token and is refused without it; a screenshot shows the sky, the water
# and the robot (pixel counts); the motor slider moved to 20 rad/s shows in
# the server's state within a second; a rectangle drawn with the mouse in
# the foot editor becomes the front foot; a command typed in the box gets its
# answer; a second client and the REPL keep working throughout.
#
#   live_browser_test.py AMPHIBOX [SCREENSHOT.png]
# Exit 0 when every check passes, 1 when one fails, 77 when no browser is
# installed (ctest counts that as skipped).
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

def find(*names):
    for n in names:
        p = shutil.which(n)
        if p:
            return p
    return None

def main():
    exe = os.path.abspath(sys.argv[1])
    shot_out = sys.argv[2] if len(sys.argv) > 2 else None
    chrome = find("chromium", "chromium-browser", "google-chrome")
    driver_bin = find("chromedriver")
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
        from selenium.webdriver.common.action_chains import ActionChains
        from selenium.webdriver.common.by import By
        from selenium.webdriver.common.keys import Keys
    except ImportError:
        chrome = None
    if not chrome or not driver_bin:
        print("live_browser_test: no chromium, chromedriver or selenium: skipped")
        return 77
    work = tempfile.mkdtemp(prefix="amph-live-browser-")
    srv = subprocess.Popen([exe, "-c", "live start 0", "-i"], cwd=work, stdin=subprocess.PIPE,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, bufsize=1)
    failures = []

    def check(cond, what):
        print(("ok   " if cond else "FAIL ") + what)
        if not cond:
            failures.append(what)

    drv = None
    try:
        line = srv.stdout.readline()
        m = re.search(r"(http://127\.0\.0\.1:(\d+)/)\?token=([0-9a-f]+)", line)
        check(m is not None, "live start prints the URL (got %r)" % line.strip())
        if not m:
            return 1
        base, port, token = m.group(1), m.group(2), m.group(3)

        def state():
            with urllib.request.urlopen(base + "api/state?token=" + token, timeout=5) as r:
                return json.loads(r.read())

        opts = webdriver.ChromeOptions()
        opts.binary_location = chrome
        for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1400,1600",
                  "--disable-dev-shm-usage"):
            opts.add_argument(a)
        opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
        drv = webdriver.Chrome(service=Service(driver_bin), options=opts)
        drv.set_page_load_timeout(20)

        # without the token: refused
        drv.get(base)
        check("token" in drv.page_source and "<canvas" not in drv.page_source, "the page without its token is refused")
        drv.get_log("browser")  # that refusal's 403 is the one expected

        t0 = time.time()
        drv.get(base + "?token=" + token)
        for _ in range(100):
            if drv.execute_script("return document.querySelectorAll('[data-param]').length") > 10:
                break
            time.sleep(0.1)
        check(drv.execute_script("return document.querySelectorAll('[data-param]').length") > 10,
              "the page builds its parameter controls (%.1f s)" % (time.time() - t0))
        # the picture arrives
        for _ in range(100):
            if drv.execute_script("const v=document.getElementById('view'); return v.naturalWidth") > 0:
                break
            time.sleep(0.1)
        w = drv.execute_script("return document.getElementById('view').naturalWidth")
        check(w == 1280, "the stream's frames are 1280 wide (got %s)" % w)

        # a second client watches the same world
        with urllib.request.urlopen(base + "frame.jpg?token=" + token, timeout=5) as r:
            check(r.read(2) == b"\xff\xd8", "a second client gets a JPEG frame")

        # screenshot of the picture: sky, water and the robot's dark beam
        png = drv.find_element(By.ID, "view").screenshot_as_png
        path = os.path.join(work, "page_view.png")
        with open(path, "wb") as f:
            f.write(png)
        full = os.path.join(work, "page.png")
        drv.save_screenshot(full)
        if shot_out:
            shutil.copyfile(full, shot_out)
        counts = pixel_counts(path)
        if counts is not None:
            sky, water, dark = counts
            check(sky > 0.2 and water > 0.1 and dark > 0.002,
                  "the picture shows sky %.2f, water %.2f and the robot %.4f of its pixels" % (sky, water, dark))

        # the motor slider to 20 rad/s: the server follows within a second
        t_move = time.time()
        drv.execute_script("""
            const s = document.querySelector('input[type=range][data-param="motor.omega"]');
            s.value = 20; s.dispatchEvent(new Event('input', {bubbles:true}));
            s.dispatchEvent(new Event('change', {bubbles:true}));""")
        ok = False
        while time.time() - t_move < 1.0:
            if abs(state()["omega"] - 20.0) < 0.5:
                ok = True
                break
            time.sleep(0.05)
        check(ok, "the motor slider at 20 rad/s reaches the server within 1 s (%.2f s)" % (time.time() - t_move))

        # the motor slider spans the typical range (-60..60 rad/s), not the whole one (-500..500);
        # a value past it, typed at the console, is still taken, and the slider widens to show it
        span = drv.execute_script("""
            const s = document.querySelector('input[type=range][data-param="motor.omega"]');
            return [Number(s.min), Number(s.max)];""")
        check(span == [-60, 60], "the motor slider spans the typical -60..60 rad/s (got %s)" % span)
        srv.stdin.write("set motor.omega 150\n")
        srv.stdin.flush()
        wide = None
        for _ in range(40):
            time.sleep(0.1)
            if abs(state()["omega"] - 150.0) < 0.5:
                wide = True
                break
        check(wide is True, "a motor speed past the typical range is still taken (150 rad/s)")
        srv.stdin.write("set motor.omega 20\n")
        srv.stdin.flush()
        time.sleep(0.3)

        # a rectangle drawn with the mouse becomes the front foot
        drv.execute_script("document.getElementById('foot-which').value='front';"
                           "document.getElementById('foot-which').dispatchEvent(new Event('change'))")
        drv.find_element(By.ID, "foot-new").click()
        canvas = drv.find_element(By.ID, "foot-canvas")
        # wholly in view: WebDriver's offsets count from the centre of the visible part
        drv.execute_script("arguments[0].scrollIntoView({block: 'center'})", canvas)
        time.sleep(0.2)
        cw = canvas.size["width"]
        ch = canvas.size["height"]
        for x, y in ((0, -10), (6, -10), (6, 10), (0, 10), (0, -10)):
            px, py = drv.execute_script("return window.amphFoot.toPx(arguments[0], arguments[1])", x, y)
            ActionChains(drv).move_to_element_with_offset(canvas, px - cw / 2, py - ch / 2).click().perform()
        verts = drv.execute_script("return window.amphFoot.vertices()")
        check(len(verts) == 4, "four vertices drawn (%s)" % verts)
        drv.find_element(By.ID, "foot-apply").click()
        answer = ""
        for _ in range(50):
            answer = drv.find_element(By.ID, "foot-msg").text
            if answer:
                break
            time.sleep(0.1)
        srv.stdin.write("get foot.front.shape\n")
        srv.stdin.flush()
        got = ""
        t_end = time.time() + 5
        while time.time() < t_end:
            got = srv.stdout.readline()
            if "foot.front.shape" in got and "get foot.front.shape" not in got:
                break
        check("0 -10, 6 -10, 6 10, 0 10" in got.replace(".00", ""),
              "the drawn rectangle is the front foot at the console (%r; page said %r)" % (got.strip(), answer))

        # a command typed in the box gets its answer
        box = drv.find_element(By.ID, "cmd")
        box.send_keys("get motor.omega", Keys.ENTER)
        out = ""
        for _ in range(50):
            out = drv.find_element(By.ID, "cmd-out").text
            if "motor.omega 20" in out:
                break
            time.sleep(0.1)
        check("motor.omega 20 rad/s" in out, "a command typed in the box gets its answer")

        # a long command shows in the status line, and Stop ends it
        # (a still robot: a swimming one reaches the pool's end within a second or two)
        srv.stdin.write("set live.max_run 100000; set motor.omega 0\n")
        srv.stdin.flush()
        time.sleep(0.3)
        box.send_keys("run 50000", Keys.ENTER)
        stop = drv.find_element(By.ID, "stop")
        job = ""
        for _ in range(50):
            job = drv.find_element(By.ID, "job").text
            if stop.is_enabled() and "run 50000" in job:
                break
            time.sleep(0.1)
        check(stop.is_enabled() and "run 50000" in job and "from page" in job,
              "the status line names the running command and Stop is enabled (%r)" % job)
        stop.click()
        t_stop = time.time()
        out = ""
        for _ in range(100):
            out = drv.find_element(By.ID, "cmd-out").text
            if "interrupted at t" in out:
                break
            time.sleep(0.1)
        check("interrupted at t" in out, "Stop ends the page's run and the page says so (%.1f s)" % (time.time() - t_stop))
        if "interrupted at t" not in out:
            print("     the command box said %r; the page %r" % (out[-300:], drv.find_element(By.ID, "action-msg").text))
        for _ in range(30):
            if not stop.is_enabled():
                break
            time.sleep(0.1)
        check(not stop.is_enabled(), "Stop is disabled again once nothing runs")

        errors = [e for e in drv.get_log("browser") if e.get("level") == "SEVERE" and "favicon" not in e.get("message", "")]
        check(not errors, "no errors in the browser's console (%s)" % errors[:3])
        st = state()
        check(st["t"] > 0 and st["fps"] > 5, "the world runs (t = %.2f s, %.1f frames/s)" % (st["t"], st["fps"]))
    finally:
        if drv:
            drv.quit()
        try:
            srv.stdin.write("live stop\nquit\n")
            srv.stdin.flush()
            srv.wait(timeout=20)
        except Exception:
            srv.kill()
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0

def pixel_counts(path):
    """Fractions of sky-blue, water-blue and dark pixels, from the PNG (zlib only)."""
    import struct
    import zlib
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    if depth != 8 or ctype not in (2, 6):
        return None
    bpp = 3 if ctype == 2 else 4
    raw = zlib.decompress(idat)
    stride = w * bpp
    prev = bytearray(stride)
    sky = water = dark = 0
    i = 0
    for _ in range(h):
        ft = raw[i]
        line = bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if ft == 1:
                line[x] = (line[x] + a) & 255
            elif ft == 2:
                line[x] = (line[x] + b) & 255
            elif ft == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif ft == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        for x in range(0, stride, bpp):
            r, g, bl = line[x], line[x + 1], line[x + 2]
            if bl > 200 and r > 190 and g > 200:
                sky += 1
            elif bl > 150 and r < 90:
                water += 1
            elif r < 100 and g < 100 and bl < 110:
                dark += 1
        prev = line
    total = float(w * h)
    return sky / total, water / total, dark / total

if __name__ == "__main__":
    sys.exit(main())
