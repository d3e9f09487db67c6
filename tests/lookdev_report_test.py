#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The lookdev report (index.html) in a real browser: headless Debian Chromium through selenium
and chromedriver opens a small lookdev's page from file:// and checks, against independent
truth (`crease convert --display D --view V` of the written EXRs, oiiotool for the exposure):

- it loads with no console error and no request other than file:, data: or blob:;
- the wipe, dragged with the mouse, changes which render's pixels a probed position shows;
- +1 stop shows the display transform of twice the linear value, 0 stops of the value itself;
- every display/view of the OCIO config shows within one 8-bit code value of crease convert, on
  the renders and on a chart of saturated, out-of-gamut, dark and bright colours.

usage: lookdev_report_test.py CREASE_EXE
Exit 77 (skipped) when chromium, chromedriver, selenium, PIL or oiiotool are missing."""
import base64
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

SKIP = 77
CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"


def skip(what):
    print(f"SKIP: {what} is missing (scripts/setup installs chromium, chromium-driver, "
          "python3-selenium, python3-pil and openimageio-tools)")
    sys.exit(SKIP)


try:
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
except ImportError:
    skip("python3-selenium")
try:
    from PIL import Image
except ImportError:
    skip("python3-pil")
for program in (CHROMIUM, CHROMEDRIVER):
    if not os.access(program, os.X_OK):
        skip(program)
OIIOTOOL = shutil.which("oiiotool")
if not OIIOTOOL:
    skip("oiiotool")

WIDTH, HEIGHT = 96, 64
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)


def run(*args):
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{' '.join(args)} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return r


def cube_obj():
    v = [(x, y, z) for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)]
    faces = [(1, 2, 4, 3), (5, 7, 8, 6), (1, 5, 6, 2), (3, 4, 8, 7), (1, 3, 7, 5), (2, 6, 8, 4)]
    return "".join(f"v {x} {y} {z}\n" for x, y, z in v) + "".join(
        "f " + " ".join(map(str, f)) + "\n" for f in faces)


def make_lookdev(crease, root):
    with open(os.path.join(root, "cube.obj"), "w") as f:
        f.write(cube_obj())
    scene = {
        "camera": {"eye": [1.2, 1.0, 2.4], "target": [0, 0, 0], "up": [0, 1, 0],
                   "fov_deg": 40, "width": WIDTH, "height": HEIGHT},
        "meshes": [{"obj": "cube.obj", "subdiv": {"scheme": "catmark", "level": 2},
                    "material": "m"}],
        "materials": {"m": {"type": "skin", "albedo": [0.8, 0.55, 0.45], "roughness": 0.8}},
        "lights": [{"type": "directional", "name": "key", "direction": [1, 2, 3],
                    "irradiance": [3, 3, 3]}],
        "samples": 1, "max_depth": 2}
    look = {
        "scene": "scene.json",
        "variants": [{"name": "base"},
                     {"name": "pale", "materials": {"m": {"albedo": [0.45, 0.42, 0.5],
                                                          "roughness": 0.4, "specular": 2}}}],
        "lights": [
            {"name": "key", "lights": [
                {"type": "directional", "name": "key", "direction": [1, 2, 3],
                 "irradiance": [4, 3.6, 3.2]},
                {"type": "environment", "name": "sky", "color": [0.3, 0.35, 0.45]}]},
            {"name": "bright", "lights": [
                {"type": "directional", "name": "key", "direction": [-1, 1, 2],
                 "irradiance": [12, 12, 11]},
                {"type": "environment", "name": "sky", "color": [0.9, 0.8, 0.7]}]}],
        "reference": "base"}
    with open(os.path.join(root, "scene.json"), "w") as f:
        json.dump(scene, f)
    with open(os.path.join(root, "look.json"), "w") as f:
        json.dump(look, f)
    out = os.path.join(root, "out")
    run(crease, "--quiet", "lookdev", os.path.join(root, "look.json"), "-o", out, "--preview")
    return out


def converted(crease, exr, png, display, view, *more):
    """The 8-bit RGB `crease convert --display D --view V` makes of the EXR's beauty."""
    run(crease, "--quiet", "convert", exr, "-o", png, "--channels", "R,G,B", "--type", "uint8",
        "--display", display, "--view", view, *more)
    return Image.open(png).convert("RGB")


def chart():
    """WIDTH × HEIGHT working-space colours, rows from the top: hue across (every 360/WIDTH
    degrees), eight chromas (0 to 1.6: above 1 a channel is negative) times eight levels
    (2^-10 to 2^8) down. Values are float32, as a render's."""
    chromas = (0, 0.1, 0.3, 0.6, 0.9, 1.0, 1.2, 1.6)
    levels = (2 ** -10, 2 ** -7, 2 ** -4, 2 ** -2, 1, 4, 16, 256)
    rows = []
    for y in range(HEIGHT):
        s, level = chromas[y % 8], levels[(y // 8) % 8]
        row = []
        for x in range(WIDTH):
            h = 2 * math.pi * x / WIDTH
            row.append(tuple(struct.unpack("f", struct.pack("f", level * (
                1 + s * math.cos(h - k * 2 * math.pi / 3))))[0] for k in range(3)))
        rows.append(row)
    return rows


def write_pfm(path, rows):
    """A colour PFM (bottom row first, little-endian float32)."""
    with open(path, "wb") as f:
        f.write(f"PF\n{len(rows[0])} {len(rows)}\n-1.0\n".encode())
        for row in reversed(rows):
            f.write(b"".join(struct.pack("<3f", *p) for p in row))


def packed_rgb(rows):
    """The rows as creaseReport.pixels' text: three binary32 planes, bit patterns delta-coded,
    byte planes, deflated, base64 (lookdev/report_data.h's pack_planes)."""
    planes = [[p[c] for row in rows for p in row] for c in range(3)]
    total = sum(len(p) for p in planes)
    out = bytearray(4 * total)
    k = 0
    for plane in planes:
        previous = 0
        for v in plane:
            bits = struct.unpack("<I", struct.pack("<f", v))[0]
            delta = (bits - previous) & 0xffffffff
            previous = bits
            for b in range(4):
                out[b * total + k] = (delta >> (8 * b)) & 0xff
            k += 1
    return base64.b64encode(zlib.compress(bytes(out))).decode()


def browser(root):
    """Chromium with its temporary files (chromedriver's profile, and the process-singleton
    folder it otherwise leaves in /tmp on every run) under `root`, which the test removes."""
    scratch = os.path.join(root, "chromium-tmp")
    os.makedirs(scratch)
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--allow-file-access-from-files", "--force-color-profile=srgb",
              "--disable-background-networking", "--disable-component-update",
              "--no-first-run", "--disable-sync", "--window-size=1400,1400"):
        options.add_argument(a)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    env = dict(os.environ, TMPDIR=scratch)
    return webdriver.Chrome(service=Service(CHROMEDRIVER, env=env), options=options)


def wait_ready(driver, timeout=15):
    end = time.time() + timeout
    while time.time() < end:
        if driver.execute_script("return document.body.dataset.ready === 'true'"):
            driver.execute_async_script(
                "const done = arguments[arguments.length - 1]; creaseReport.whenIdle().then(done);")
            return
        time.sleep(0.05)
    sys.exit("the page never became ready")


def idle(driver):
    driver.execute_async_script(
        "const done = arguments[arguments.length - 1]; creaseReport.whenIdle().then(done);")


def canvas_pixels(driver):
    """The compare canvas's RGB, read from the page's own canvas."""
    w, h, data = driver.execute_script("""
        const c = document.getElementById('compare-a');
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        return [c.width, c.height, Array.from(d)];""")
    return w, h, data


def pixel(data, w, x, y):
    o = (y * w + x) * 4
    return tuple(data[o:o + 3])


def click(driver, selector):
    driver.find_element(By.CSS_SELECTOR, selector).click()


def choose(driver, cell, slot):
    click(driver, f"#grid button[data-cell='{cell}'][data-slot='{slot}']")
    idle(driver)


def choose_view(driver, v):
    """Display view v, chosen as the page's view menu does, and drawn."""
    driver.execute_async_script(
        "const done = arguments[arguments.length - 1];"
        "document.getElementById('view').value = String(arguments[0]);"
        "creaseReport.chooseView(arguments[0]).then(done);", v)
    idle(driver)


def set_range(driver, element_id, value):
    driver.execute_script("""
        const e = document.getElementById(arguments[0]);
        e.value = String(arguments[1]);
        e.dispatchEvent(new Event('input', {bubbles: true}));""", element_id, value)
    idle(driver)


def main():
    crease = sys.argv[1]
    start = time.time()
    root = tempfile.mkdtemp(prefix="crease_report_test_")
    try:
        out = make_lookdev(crease, root)
        with open(os.path.join(out, "report", "data.js")) as f:
            text = f.read()
        data = json.loads(text[text.index("(") + 1:text.rindex(")")])
        cells = data["cells"]
        views = data["views"]
        # Cells: key/base, key/pale, bright/base, bright/pale.
        exr = [os.path.join(out, c["exr"]) for c in cells]

        driver = browser(root)
        try:
            driver.get("file://" + os.path.join(out, "index.html"))
            wait_ready(driver)

            # Wipe: A = key/base, B = key/pale (they differ on the cube), split dragged with the
            # mouse across the canvas.
            choose(driver, 0, "a")
            choose(driver, 1, "b")
            truth0 = converted(crease, exr[0], os.path.join(root, "t0.png"), views[0]["display"],
                               views[0]["view"])
            truth1 = converted(crease, exr[1], os.path.join(root, "t1.png"), views[0]["display"],
                               views[0]["view"])
            # A probe column where the two renders differ clearly.
            px = py = None
            for y in range(HEIGHT // 4, 3 * HEIGHT // 4):
                for x in range(WIDTH // 3, 2 * WIDTH // 3):
                    a, b = truth0.getpixel((x, y)), truth1.getpixel((x, y))
                    if sum(abs(p - q) for p, q in zip(a, b)) > 30:
                        px, py = x, y
                        break
                if px is not None:
                    break
            check(px is not None, "no pixel where key/base and key/pale differ")
            canvas = driver.find_element(By.ID, "compare-a")
            box = canvas.rect

            def drag_to(fraction):
                x = int(box["width"] * fraction - box["width"] / 2)
                ActionChains(driver).move_to_element_with_offset(canvas, 0, 0).click_and_hold() \
                    .move_to_element_with_offset(canvas, x, 0).release().perform()
                idle(driver)

            if px is not None:
                drag_to(0.95)  # split right of the probe: A there
                w, h, shown = canvas_pixels(driver)
                check(max(abs(p - q) for p, q in zip(pixel(shown, w, px, py),
                                                     truth0.getpixel((px, py)))) <= 1,
                      f"wipe right of ({px}, {py}) does not show A")
                drag_to(0.05)  # split left of the probe: B there
                w, h, shown = canvas_pixels(driver)
                check(max(abs(p - q) for p, q in zip(pixel(shown, w, px, py),
                                                     truth1.getpixel((px, py)))) <= 1,
                      f"wipe left of ({px}, {py}) does not show B")
            set_range(driver, "wipe", 1000)  # A everywhere from here on

            # Exposure: +1 stop is the display transform of 2× the linear value.
            doubled = os.path.join(root, "doubled.exr")
            run(OIIOTOOL, exr[0], "--ch", "R,G,B", "--mulc", "2,2,2", "-d", "float", "-o", doubled)
            truth2 = converted(crease, doubled, os.path.join(root, "t2.png"), views[0]["display"],
                               views[0]["view"])
            probes = [(x, y) for y in range(0, HEIGHT, 4) for x in range(0, WIDTH, 4)]

            def worst(truth):
                w, h, shown = canvas_pixels(driver)
                check((w, h) == (WIDTH, HEIGHT), f"the canvas is {w}×{h}")
                return max(max(abs(p - q) for p, q in zip(pixel(shown, w, x, y),
                                                          truth.getpixel((x, y))))
                           for x, y in probes)

            set_range(driver, "exposure", 1)
            e1 = worst(truth2)
            check(e1 <= 1, f"+1 stop differs from convert of 2× by {e1} code values")
            click(driver, "#exposure-reset")
            idle(driver)
            e0 = worst(truth0)
            check(e0 <= 1, f"0 stops differs from convert by {e0} code values")

            # Every display/view, on both variants (under the key light, and the brighter light's
            # base): within one code value of crease convert, over a grid of pixels and the
            # render's brightest pixel.
            results = []
            for cell in (0, 1, 2):
                choose(driver, cell, "a")
                for v, view in enumerate(views):
                    choose_view(driver, v)
                    truth = converted(crease, exr[cell], os.path.join(root, f"v{cell}_{v}.png"),
                                      view["display"], view["view"])
                    bright = max(((x, y) for y in range(HEIGHT) for x in range(WIDTH)),
                                 key=lambda p: sum(truth.getpixel(p)))
                    w, h, shown = canvas_pixels(driver)
                    err = max(max(abs(p - q) for p, q in zip(pixel(shown, w, x, y),
                                                             truth.getpixel((x, y))))
                              for x, y in probes + [bright])
                    results.append((cells[cell]["exr"], view["display"], view["view"], err))
                    check(err <= 1, f"{cells[cell]['exr']} {view['display']} / {view['view']}: "
                                    f"{err} code values from crease convert")
            for r in results:
                print(f"{r[0]}: {r[1]} / {r[2]}: max {r[3]} code values")

            # The chart shown as cell 0 in every view: every pixel within one code value of
            # crease convert of the same floats.
            colours = chart()
            write_pfm(os.path.join(root, "chart.pfm"), colours)
            with open(os.path.join(out, "report", "cells", "chart.js"), "w") as f:
                f.write(f'creaseReport.pixels(0, "{packed_rgb(colours)}");\n')
            charted = json.loads(json.dumps(data))
            charted["cells"][0]["pixels"] = "report/cells/chart.js"
            with open(os.path.join(out, "report", "data.js"), "w") as f:
                f.write("creaseReport.data(" + json.dumps(charted) + ");\n")
            driver.get("file://" + os.path.join(out, "index.html"))
            wait_ready(driver)
            choose(driver, 0, "a")
            set_range(driver, "wipe", 1000)
            for v, view in enumerate(views):
                choose_view(driver, v)
                truth = converted(crease, os.path.join(root, "chart.pfm"),
                                  os.path.join(root, f"chart_{v}.png"), view["display"],
                                  view["view"], "--from", data["working_space"])
                w, h, shown = canvas_pixels(driver)
                check((w, h) == (WIDTH, HEIGHT), f"the chart's canvas is {w}×{h}")
                errors = [max(abs(p - q) for p, q in zip(pixel(shown, w, x, y),
                                                         truth.getpixel((x, y))))
                          for y in range(HEIGHT) for x in range(WIDTH)]
                off = sum(1 for e in errors if e > 0)
                print(f"chart: {view['display']} / {view['view']}: max {max(errors)} code values, "
                      f"{off} of {len(errors)} pixels off by one")
                check(max(errors) <= 1, f"chart {view['display']} / {view['view']}: "
                                        f"{max(errors)} code values from crease convert")
                # Off by one only where the two sides round a value next to a half code value
                # apart: rare.
                check(off <= len(errors) // 100, f"chart {view['display']} / {view['view']}: "
                                                 f"{off} pixels off by one")

            # Sweeps, failed cells, hostile names, the metrics table: the same folder's data made
            # into a sweep of two steps, one failed render and markup in every name.
            hostile = "</script><b>x"
            edited = json.loads(json.dumps(data))
            edited["title"] = hostile
            edited["command"] = "crease lookdev <i>look</i>.json -o 'out' && echo &amp;"
            edited["variants"][1] = hostile
            for step, lighting in enumerate(edited["lightings"]):
                lighting["sweep"] = "orbit"
                lighting["step"] = step
            edited["cells"][3]["pixels"] = None
            edited["cells"][3]["error"] = "render failed: <img src=x onerror=alert(1)>"
            with open(os.path.join(out, "report", "data.js"), "w") as f:
                f.write("creaseReport.data(" + json.dumps(edited) + ");\n")
            driver.get("file://" + os.path.join(out, "index.html"))
            wait_ready(driver)
            check(driver.title == hostile, f"title {driver.title!r}")
            check(driver.find_element(By.ID, "command").text == edited["command"],
                  "the command is not shown verbatim")
            check(not driver.find_elements(By.CSS_SELECTOR, "#grid b, #grid img, #command i"),
                  "a name became markup")
            headers = [e.text for e in driver.find_elements(By.CSS_SELECTOR, "#grid th")]
            check(hostile in headers, f"the variant's name is not a column heading: {headers}")
            rows = driver.find_elements(By.CSS_SELECTOR, "#grid tr")
            check(len(rows) == 2, f"a sweep of two steps makes {len(rows) - 1} rows, not 1")
            scrub = driver.find_elements(By.CSS_SELECTOR, "#grid input[type=range]")
            check(len(scrub) == 1, "no sweep scrubber")
            if scrub:
                set_range_element = scrub[0]
                driver.execute_script("""
                    arguments[0].value = '1';
                    arguments[0].dispatchEvent(new Event('input', {bubbles: true}));""",
                                      set_range_element)
                idle(driver)
                failed = driver.find_elements(By.CSS_SELECTOR, "#grid .failed")
                check(len(failed) == 1 and "failed" in failed[0].text and
                      "<img src=x onerror=alert(1)>" in failed[0].text,
                      "step 1's failed render does not show its error as text")
                cells_shown = [b.get_attribute("data-cell") for b in
                               driver.find_elements(By.CSS_SELECTOR, "#grid button[data-slot=a]")]
                check(cells_shown == ["2", "3"], f"step 1 shows cells {cells_shown}")
            metric_rows = driver.find_elements(By.CSS_SELECTOR, "#metrics tbody tr")
            check(len(metric_rows) == sum(1 for c in cells if c["metrics"]),
                  f"{len(metric_rows)} metrics rows")
            click(driver, "#metrics th[data-key=psnr_db]")
            psnr = [float(r.find_elements(By.TAG_NAME, "td")[4].text.replace("∞", "inf"))
                    for r in driver.find_elements(By.CSS_SELECTOR, "#metrics tbody tr")]
            check(psnr == sorted(psnr), f"PSNR not sorted: {psnr}")
            print(f"sweep, failed cell, hostile names: columns {headers[1:]}, PSNR sorted {psnr}")

            # No console error; no request other than file:, data:, blob:.
            for entry in driver.get_log("browser"):
                check(entry["level"] != "SEVERE", f"console: {entry['message']}")
            urls = set()
            for entry in driver.get_log("performance"):
                message = json.loads(entry["message"])["message"]
                if message.get("method") == "Network.requestWillBeSent":
                    urls.add(message["params"]["request"]["url"])
            check(any(u.endswith("index.html") for u in urls), "the page's request was not seen")
            for u in urls:
                check(u.split(":", 1)[0] in ("file", "data", "blob"), f"network request: {u}")
        finally:
            driver.quit()
    finally:
            shutil.rmtree(root, ignore_errors=True)
    print(f"lookdev_report_test: {len(failures)} failure(s), {time.time() - start:.1f} s")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
