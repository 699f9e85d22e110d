#!/usr/bin/python3
"""End-to-end test of `cpwalk serve` in a real headless browser (docs/serve.md).

    test_browser.py CPWALK_BINARY SIM OUT_DIR

Starts `cpwalk serve --sim SIM` on a free loopback port, opens the page in headless Chromium
(Debian's chromium + chromium-driver, driven by python3-selenium), and checks, through the
server's /api/state:
  * holding W for 5 s walks the robot forward (stride speed >= 0.05 m/s);
  * key press -> command applied within 2 control cycles (server's count), and the page's
    measured wall-clock latency;
  * the state stream reaches the page at >= 30 Hz;
  * a push from the page's buttons appears in the state (count, impulse);
  * a screenshot of the page is not blank;
  * the cycle time with the viewer connected against the same run without it (reported).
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


def hold_key(driver, key, seconds):
    from selenium.webdriver.common.action_chains import ActionChains
    ActionChains(driver).key_down(key).perform()
    time.sleep(seconds)
    ActionChains(driver).key_up(key).perform()


def main():
    binary, sim, out = sys.argv[1], sys.argv[2], sys.argv[3]
    if not shutil.which("chromium") or not shutil.which("chromedriver"):
        print("SKIPPED: chromium or chromedriver not installed (bash scripts/install_deps.sh)")
        return SKIP
    os.makedirs(out, exist_ok=True)
    port = free_port()
    server = subprocess.Popen([binary, "serve", "--sim", sim, "--port", str(port), "--out",
                               os.path.join(out, "runs")], stdout=subprocess.PIPE, text=True)
    user_dir = tempfile.mkdtemp(prefix="cpwalk-chromium-")
    driver = None
    try:
        line = server.stdout.readline()
        assert f"http://127.0.0.1:{port}/" in line, line
        wait_until(lambda: get_state(port)["cycle"] > 10, 30, "the loop to run")
        # Cycle timing without any viewer, after the robot has started stepping in place.
        no_view = timing(port, 10)
        driver = browser(user_dir)
        driver.get(f"http://127.0.0.1:{port}/")
        wait_until(lambda: driver.execute_script("return window.cpwalk && window.cpwalk.frames > 20"),
                   30, "the page to receive states")
        with_view = timing(port, 10)  # the same window length, with the page connected
        # Stream rate seen by the page.
        rate = wait_until(lambda: driver.execute_script("return window.cpwalk.rateHz"), 10, "a rate")
        # Hold W for 5 s: the robot walks forward.
        body = driver.find_element("tag name", "body")
        body.click()
        s0 = get_state(port)
        hold_key(driver, "w", 5.0)
        s1 = get_state(port)
        latency = driver.execute_script("return window.cpwalk.keyLatency")
        if latency:  # the server's wall time from the key's command arriving to the cycle using it
            latency["server_ms"] = driver.execute_script("return window.cpwalk.keyServerMs")
        stride_speed = s1["loop"]["velocity"][0]
        dx = s1["com"][0] - s0["com"][0]
        # Push from the page (the "forward" button of the push grid) and see it in the state.
        pushes0 = s1["loop"]["pushes"]
        driver.execute_script(
            "document.querySelectorAll('#push-buttons button')[1].click()")
        s2 = wait_until(lambda: (lambda s: s if s["loop"]["pushes"] > pushes0 else None)(
            get_state(port)), 5, "the push in the state")
        time.sleep(1.0)
        png = os.path.join(out, f"page_{sim}.png")
        driver.save_screenshot(png)
        colours, var = screenshot_not_blank(png)
        errors = driver.execute_script("return window.cpwalk.errors")
        webgl = driver.execute_script("return window.cpwalk.webgl")
        report = {
            "sim": sim, "stride_speed_mps": stride_speed, "walked_m": dx,
            "key_latency": latency, "stream_hz": rate,
            "push": {"pushes": s2["loop"]["pushes"], "impulse": s2["loop"]["last_push"]},
            "screenshot": {"path": png, "colours": colours, "variance": var, "webgl": webgl},
            "step_us_no_viewer": {"median": no_view[0], "p99": no_view[1]},
            "step_us_with_viewer": {"median": with_view[0], "p99": with_view[1]},
            "page_errors": errors}
        print(json.dumps(report, indent=1))
        with open(os.path.join(out, f"report_{sim}.json"), "w") as f:
            json.dump(report, f, indent=1)
        failures = []
        if stride_speed < 0.05:
            failures.append(f"stride speed {stride_speed:.3f} m/s < 0.05 after holding W 5 s")
        if not latency or latency["cycles"] is None or latency["cycles"] > 2:
            failures.append(f"key -> command latency {latency} > 2 control cycles")
        if rate < 30:
            failures.append(f"state stream {rate:.1f} Hz < 30 Hz")
        if abs(s2["loop"]["last_push"][0]) + abs(s2["loop"]["last_push"][1]) <= 0:
            failures.append("the push is not in the state")
        if colours < 20 or var < 20:
            failures.append(f"screenshot looks blank ({colours} colours, variance {var:.1f})")
        if not webgl:
            failures.append("the page has no WebGL")
        if errors:
            failures.append(f"the server rejected the page's messages: {errors}")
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
