#!/usr/bin/python3
"""End-to-end test of `cpwalk serve` in a real headless browser (docs/serve.md).

    test_browser.py CPWALK_BINARY SIM OUT_DIR

Starts `cpwalk serve --sim SIM` on a free loopback port, opens the page in headless Chromium
(Debian's chromium + chromium-driver, driven by python3-selenium), and checks, through the
server's /api/state:
  * holding W for 5 s walks the robot forward (stride speed >= 0.05 m/s);
  * key press -> command applied within 2 control cycles (server's count), and the page's
    measured wall-clock latency;
  * the state stream is live: the page receives frames all through the 5 s walk, its latest
    state trails the server's by a few cycles at most (the rate is reported, not asserted: it
    is wall-clock and falls on a loaded machine);
  * a hand pull from the page's buttons (admittance mode) adds a forward velocity to the
    command given to the controller;
  * a push from the page's buttons appears in the state (count, impulse);
  * a screenshot of the page is not blank;
  * the cycle time with the page connected against the same run before the browser started
    (reported; both at 4x for one window of 250 cycles);
  * "save run" writes a run directory as `cpwalk run` does (log.csv with a row per cycle,
    summary.json naming the simulator, the figures), and `cpwalk view` of that directory plays
    it in the page (a non-blank screenshot).
Skips (exit 0 with a SKIPPED line, ctest SKIP_RETURN_CODE 77) only if chromium is missing.
"""
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request

SKIP = 77


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def get_state(port):
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/state", timeout=5) as r:
        return json.loads(r.read())


def wait_until(pred, timeout, what):
    t0 = time.time()
    while time.time() - t0 < timeout:
        v = pred()
        if v:
            return v
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


def pull_from_page(driver, port, clicks=3):
    """Clicks the page's forward pull button (a 2 s pull) until the command shows it: a click
    can be lost while the page's socket is busy (once in a CI run: no pull within 3 s)."""
    for attempt in range(clicks):
        driver.execute_script("document.querySelectorAll('#pull-buttons button')[1].click()")
        try:
            return wait_until(lambda: (lambda s: s if s["cmd"]["vx"] > 0.05 else None)(
                get_state(port)), 4, "the hand pull in the command")
        except AssertionError:
            if attempt == clicks - 1:
                raise


def browser(user_dir):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    opts = webdriver.ChromeOptions()
    opts.binary_location = shutil.which("chromium")
    for a in ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
              "--disable-background-networking", "--disable-component-update", "--disable-sync",
              "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
              "--window-size=1280,800", f"--user-data-dir={user_dir}"]:
        opts.add_argument(a)
    return webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=opts)


def screenshot_not_blank(png_path):
    from PIL import Image
    img = Image.open(png_path).convert("RGB").resize((160, 100))
    px = list(img.getdata())
    colours = len(set(px))
    mean = [sum(p[i] for p in px) / len(px) for i in range(3)]
    var = sum((p[0] - mean[0]) ** 2 for p in px) / len(px)
    return colours, var


def timing(port, seconds):
    """Median and p99 of the whole cycle (controller + plant) over the server's recent window."""
    time.sleep(seconds)
    s = get_state(port)
    return s["loop"]["step_us_median"], s["loop"]["step_us_p99"], s["cycle_us"]


def check_run_dir(path, sim, cycles):
    """The saved run directory: rows of log.csv, summary.json's simulator, the figures."""
    with open(os.path.join(path, "log.csv")) as f:
        rows = sum(1 for _ in f) - 1
    with open(os.path.join(path, "summary.json")) as f:
        summary = json.load(f)
    figures = sorted(n for n in os.listdir(path) if n.endswith(".png"))
    return {"dir": path, "rows": rows, "cycles_at_save": cycles, "sim": summary.get("sim"),
            "figures": figures}


def open_page(driver, port):
    driver.get(f"http://127.0.0.1:{port}/")
    wait_until(lambda: driver.execute_script("return window.cpwalk && window.cpwalk.frames > 20"),
               30, "the page to receive states")


def set_speed(driver, factor):
    """The page's speed selector (a `speed` message); waits until the server reports it."""
    driver.execute_script(
        f"const s = document.getElementById('speed'); s.value = '{factor}';"
        "s.dispatchEvent(new Event('change'));")
    wait_until(lambda: driver.execute_script(
        f"return window.cpwalk.state && window.cpwalk.state.loop.speed === {factor}"), 5,
        f"speed {factor}")


def check_replay(driver, binary, run_dir, png):
    """`cpwalk view RUN_DIR`: the page plays the saved run; returns the replayed time reached."""
    port = free_port()
    viewer = subprocess.Popen([binary, "view", run_dir, "--port", str(port)],
                              stdout=subprocess.PIPE, text=True)
    try:
        assert f"http://127.0.0.1:{port}/" in viewer.stdout.readline()
        driver.get(f"http://127.0.0.1:{port}/")
        t = wait_until(lambda: driver.execute_script(
            "const s = window.cpwalk && window.cpwalk.state; return s && s.t > 1 ? s.t : 0"), 20,
            "the replay to play")
        driver.save_screenshot(png)
        colours, var = screenshot_not_blank(png)
        assert colours >= 20 and var >= 20, f"replay screenshot looks blank ({colours}, {var})"
        return t
    finally:
        viewer.terminate()
        viewer.wait(timeout=10)


def hold_key(driver, key, seconds):
    from selenium.webdriver.common.action_chains import ActionChains
    ActionChains(driver).key_down(key).perform()
    time.sleep(seconds)
    ActionChains(driver).key_up(key).perform()


def check_dropped_when_disconnected(driver, server):
    """Stops the server; a click then must be counted as dropped and said on the page."""
    server.terminate()
    server.wait(timeout=10)
    wait_until(lambda: not driver.execute_script("return window.cpwalk.connected"), 10,
               "the page to see the socket closed")
    driver.execute_script("document.getElementById('btn-pause').click()")
    return driver.execute_script(
        "return {dropped: window.cpwalk.dropped, connected: window.cpwalk.connected,"
        " message: document.getElementById('message').textContent}")


def main():
    binary, sim, out = sys.argv[1], sys.argv[2], sys.argv[3]
    if not shutil.which("chromium") or not shutil.which("chromedriver"):
        print("SKIPPED: chromium or chromedriver not installed (bash scripts/install_deps.sh)")
        return SKIP
    os.makedirs(out, exist_ok=True)
    began = time.time()
    port = free_port()
    server = subprocess.Popen([binary, "serve", "--sim", sim, "--port", str(port), "--speed", "4",
                               "--out", os.path.join(out, "runs")], stdout=subprocess.PIPE,
                              text=True)
    user_dir = tempfile.mkdtemp(prefix="cpwalk-chromium-")
    driver = None
    try:
        line = server.stdout.readline()
        assert f"http://127.0.0.1:{port}/" in line, line
        wait_until(lambda: get_state(port)["cycle"] > 10, 30, "the loop to run")
        phases = {"start": round(time.time() - began, 1)}
        # Cycle timing without a browser, then with the page connected: each over the server's
        # window of 250 cycles, run at 4x (--speed 4: the same cycles in a quarter of the time).
        no_view = timing(port, 3.5)
        driver = browser(user_dir)
        open_page(driver, port)
        with_view = timing(port, 3.5)
        set_speed(driver, 1)
        phases["timing"] = round(time.time() - began, 1)
        # Hold W for 5 s: the robot walks forward.
        body = driver.find_element("tag name", "body")
        body.click()
        s0 = get_state(port)
        frames0 = driver.execute_script("return window.cpwalk.frames")
        hold_key(driver, "w", 5.0)
        s1 = get_state(port)
        frames = driver.execute_script("return window.cpwalk.frames") - frames0
        page_cycle = driver.execute_script("return window.cpwalk.state.cycle")
        latency = driver.execute_script("return window.cpwalk.keyLatency")
        if latency:  # the server's wall time from the key's command arriving to the cycle using it
            latency["server_ms"] = driver.execute_script("return window.cpwalk.keyServerMs")
        phases["walk"] = round(time.time() - began, 1)
        # Stream rate seen by the page (over its last whole second, the page connected for 5 s).
        rate = driver.execute_script("return window.cpwalk.rateHz")
        stride_speed = s1["loop"]["velocity"][0]
        dx = s1["com"][0] - s0["com"][0]
        # Pull the hands forward from the page (no key held: the admittance alone moves it).
        wait_until(lambda: abs(get_state(port)["cmd"]["vx"]) < 0.02, 5, "the command back to 0")
        pulled = pull_from_page(driver, port)
        # Push from the page (the "forward" button of the push grid) and see it in the state.
        pushes0 = pulled["loop"]["pushes"]
        driver.execute_script(
            "document.querySelectorAll('#push-buttons button')[1].click()")
        s2 = wait_until(lambda: (lambda s: s if s["loop"]["pushes"] > pushes0 else None)(
            get_state(port)), 5, "the push in the state")
        time.sleep(1.0)
        png = os.path.join(out, f"page_{sim}.png")
        driver.save_screenshot(png)
        colours, var = screenshot_not_blank(png)
        phases["pull_push_screenshot"] = round(time.time() - began, 1)
        cycles_before_save = get_state(port)["cycle"]
        driver.execute_script("document.getElementById('btn-save').click()")
        saved = wait_until(lambda: driver.execute_script("return window.cpwalk.saved"), 40,
                           "the saved run")
        run = check_run_dir(saved, sim, cycles_before_save)
        phases["save"] = round(time.time() - began, 1)
        dropped = check_dropped_when_disconnected(driver, server)
        phases["disconnected"] = round(time.time() - began, 1)
        replay_t = check_replay(driver, binary, saved, os.path.join(out, f"replay_{sim}.png"))
        phases["replay"] = round(time.time() - began, 1)
        errors = driver.execute_script("return window.cpwalk.errors")
        webgl = driver.execute_script("return window.cpwalk.webgl")
        report = {
            "sim": sim, "stride_speed_mps": stride_speed, "walked_m": dx,
            "key_latency": latency, "stream_hz": rate, "frames_during_walk": frames,
            "page_cycles_behind": s1["cycle"] - page_cycle,
            "pull_cmd_vx": pulled["cmd"]["vx"], "saved": run, "replayed_to_s": replay_t,
            "push": {"pushes": s2["loop"]["pushes"], "impulse": s2["loop"]["last_push"]},
            "screenshot": {"path": png, "colours": colours, "variance": var, "webgl": webgl},
            "step_us_no_viewer": {"median": no_view[0], "p99": no_view[1]},
            "step_us_with_viewer": {"median": with_view[0], "p99": with_view[1]},
            "page_errors": errors, "dropped_when_disconnected": dropped,
            "test_seconds": round(time.time() - began, 1),
            "phases_s": phases}
        print(json.dumps(report, indent=1))
        with open(os.path.join(out, f"report_{sim}.json"), "w") as f:
            json.dump(report, f, indent=1)
        failures = []
        if stride_speed < 0.05:
            failures.append(f"stride speed {stride_speed:.3f} m/s < 0.05 after holding W 5 s")
        if not latency or latency["cycles"] is None or latency["cycles"] > 2:
            failures.append(f"key -> command latency {latency} > 2 control cycles")
        walk_cycles = s1["cycle"] - s0["cycle"]
        if frames < 5 or walk_cycles <= 0:
            failures.append(f"state stream not live: {frames} frames while the loop ran "
                            f"{walk_cycles} cycles")
        if s1["cycle"] - page_cycle > max(4, walk_cycles // 4):
            failures.append(f"the page's state is {s1['cycle'] - page_cycle} cycles behind")
        if run["rows"] < 0.9 * cycles_before_save or run["sim"] != sim or not run["figures"]:
            failures.append(f"the saved run is incomplete: {run}")
        if abs(s2["loop"]["last_push"][0]) + abs(s2["loop"]["last_push"][1]) <= 0:
            failures.append("the push is not in the state")
        if colours < 20 or var < 20:
            failures.append(f"screenshot looks blank ({colours} colours, variance {var:.1f})")
        if not webgl:
            failures.append("the page has no WebGL")
        if errors:
            failures.append(f"the server rejected the page's messages: {errors}")
        if dropped["dropped"] < 1 or "not sent" not in dropped["message"] or dropped["connected"]:
            failures.append(f"a click on a closed socket was not reported: {dropped}")
        if s2["fallen"]:
            failures.append("the robot fell")
        for f in failures:
            print("FAILED:", f)
        print("browser test:", "FAILED" if failures else "passed")
        return 1 if failures else 0
    finally:
        if driver:
            driver.quit()
        server.terminate()
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:
            server.kill()
        shutil.rmtree(user_dir, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
