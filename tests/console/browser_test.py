#!/usr/bin/python3
"""The console in a real browser (Debian's chromium + chromium-driver, python3-selenium):
upload the thesis sphere, slice it, queue it on the embedded simulated machine, watch the
layers complete, pause and resume from the keyboard, check the history.

Usage: browser_test.py CLOUDRP_EXE SOURCE_DIR
Exit 0 passed, 1 failed, 77 skipped (no chromium, chromium-driver or selenium).
CLOUDRP_SCREENSHOT_DIR=DIR also saves the screenshots of docs/console.md there.
Waits poll the page with generous deadlines (x4 under CLOUDRP_SANITIZED); no fixed sleeps.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

SKIP = 77


def skip(why):
    print(f"SKIP: {why}")
    sys.exit(SKIP)


try:
    from selenium import webdriver
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys
    from selenium.webdriver.chrome.service import Service
except ImportError:
    skip("python3-selenium is not installed (scripts/deps.sh installs it)")

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver") or ("/usr/bin/chromedriver" if os.path.exists("/usr/bin/chromedriver") else None)
if not CHROMIUM or not DRIVER:
    skip("chromium or chromium-driver is not installed (scripts/deps.sh installs them)")

EXE, SOURCE = sys.argv[1], sys.argv[2]
SCALE = 4.0 if os.environ.get("CLOUDRP_SANITIZED") else 1.0
SHOTS = os.environ.get("CLOUDRP_SCREENSHOT_DIR")


def wait(what, pred, timeout):
    deadline = time.monotonic() + timeout * SCALE
    while time.monotonic() < deadline:
        try:
            v = pred()
            if v:
                return v
        except Exception:  # the page re-renders under us: try again
            pass
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {what}")


def shot(driver, name, width=1280):
    """The whole page at this width, for docs/console.md (only with CLOUDRP_SCREENSHOT_DIR)."""
    if not SHOTS:
        return
    height = driver.execute_script("return document.documentElement.scrollHeight")
    driver.set_window_size(width, max(600, min(height + 40, 4000)))
    driver.save_screenshot(os.path.join(SHOTS, name))
    driver.set_window_size(1280, 1000)


def main():
    tmp = tempfile.mkdtemp(prefix="cloudrp-browser-")
    server = None
    driver = None
    try:
        sphere = os.path.join(tmp, "sphere.ply")
        subprocess.run([EXE, "synth", "sphere", "-o", sphere], check=True, capture_output=True)
        out = open(os.path.join(tmp, "serve.out"), "w+")
        server = subprocess.Popen([EXE, "serve", "--machines", os.path.join(SOURCE, "config", "profiles"),
                                   "--state-dir", os.path.join(tmp, "state"), "--bind", "127.0.0.1:0",
                                   "--sim-layer-ms", "500"], stdout=out, stderr=subprocess.STDOUT)

        def address():
            out.seek(0)
            m = re.search(r"listening on (http://127\.0\.0\.1:\d+/)", out.read())
            return m.group(1) if m else None
        url = wait("the server's address", address, 60)

        opts = webdriver.ChromeOptions()
        opts.binary_location = CHROMIUM
        for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                  "--window-size=1280,1000", "--no-first-run", "--disable-extensions",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--disable-default-apps", "--metrics-recording-only", "--no-proxy-server"):
            opts.add_argument(a)
        driver = webdriver.Chrome(service=Service(DRIVER), options=opts)
        driver.get(url)
        q = lambda css: driver.find_element(By.CSS_SELECTOR, css)
        shipped = len([f for f in os.listdir(os.path.join(SOURCE, "config", "profiles")) if f.endswith(".yaml")])
        wait("every shipped machine", lambda: len(driver.find_elements(By.CSS_SELECTOR, "#machines .card")) == shipped, 30)
        wait("the machines read idle", lambda: driver.execute_script(
            "const c = [...document.querySelectorAll('#machines .card')];"
            "return c.length == arguments[0] && c.every(e => e.textContent.includes('state: idle'));", shipped), 30)
        q("#who").send_keys("ada" + Keys.TAB)

        # The keyboard: "n" goes to the file field.
        q("body").send_keys("n")
        assert driver.switch_to.active_element.get_attribute("id") == "file", "n does not focus the file field"

        # Upload the sphere for the variable machine with the thesis's settings; slicing in the background.
        q("#file").send_keys(sphere)
        for o in q("#machine").find_elements(By.TAG_NAME, "option"):
            if o.get_attribute("value") == "sim-variable":
                o.click()
        tol, minl = q("#tol"), q("#min_layer")
        tol.clear(); tol.send_keys("0.08")
        minl.clear(); minl.send_keys("0.04")
        q("#submit").send_keys(Keys.ENTER)
        row = "#jobs tbody tr[data-job='1']"
        # The page redraws its tables on every event: read them in one script call, and
        # press buttons by finding them again until the key reaches one.
        text = lambda css: driver.execute_script(
            "const e = document.querySelector(arguments[0]); return e ? e.textContent : '';", css)
        state = lambda: text(row + " td.state")

        def press(css):
            def once():
                q(css).send_keys(Keys.ENTER)
                return True
            wait(f"to press {css}", once, 30)
        wait("the job to appear", lambda: driver.find_elements(By.CSS_SELECTOR, row), 30)
        wait("the slicing to finish with a plan", lambda: state().startswith("ready"), 300)
        wait("the plan shown", lambda: "yes" in text("#d-plan") and "saving" in text("#d-plan"), 30)
        layers = int(re.search(r"/ (\d+)", text(row + " td.layers")).group(1))
        assert 5 <= layers <= 16, f"{layers} layers for the sphere"
        shot(driver, "console-plan.png")

        # Queue it from the keyboard, watch layers complete.
        press(row + " button[data-action='start']")
        wait("the build to start", lambda: state().startswith("building"), 60)
        built = lambda: int(re.match(r"(\d+) /", text(row + " td.layers")).group(1))
        wait("two layers built", lambda: built() >= 2, 60)
        wait("the measured ETA", lambda: "measured" in text("#d-eta"), 60)
        shot(driver, "console-building.png")

        press(row + " button[data-action='pause']")
        wait("the job paused", lambda: state().startswith("paused"), 60)
        at_pause = built()
        assert at_pause < layers, "paused after the last layer"
        press(row + " button[data-action='resume']")
        wait("the job completed", lambda: state().startswith("completed"), 120)
        assert built() == layers, f"{built()} of {layers} built"

        # The history names who did what.
        def history():
            return driver.execute_script(
                "return [...document.querySelectorAll('#history li')].map(li => [li.dataset.kind, li.textContent]);")
        wait("the history complete", lambda: any(k == "completed" for k, _ in history()), 30)
        h = history()
        kinds = [k for k, _ in h]
        for k in ("created", "sliced", "ready", "queued", "building", "pause_requested", "paused",
                  "resume_requested", "completed"):
            assert k in kinds, f"no '{k}' in the history: {kinds}"
        assert any(k == "paused" and "ada" in t for k, t in h), "the pause is not ada's"
        assert any(k == "queued" and "ada" in t for k, t in h), "the queueing is not ada's"
        shot(driver, "console-history.png")
        shot(driver, "console-tablet.png", 820)  # a tablet, upright
        driver.quit()
        driver = None
        # The server stops cleanly on SIGTERM, and a sanitized one reports nothing.
        server.terminate()
        rc = server.wait(60 * SCALE)
        server = None
        out.seek(0)
        log = out.read()
        assert rc == 0, f"cloudrp serve exited {rc}:\n{log}"
        assert "ERROR: AddressSanitizer" not in log and "runtime error:" not in log and \
            "LeakSanitizer" not in log, f"sanitizer report from cloudrp serve:\n{log}"
        print(f"browser test passed: the sphere sliced into {layers} layers, paused at {at_pause}, completed")
        return 0
    finally:
        if driver:
            driver.quit()
        if server:
            server.terminate()
            try:
                server.wait(30)
            except subprocess.TimeoutExpired:
                server.kill()
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    try:
        sys.exit(main())
    except AssertionError as e:
        print(f"FAILED: {e}")
        sys.exit(1)
