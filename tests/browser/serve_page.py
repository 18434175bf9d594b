"""The `cutfold serve` page in headless Chromium (Debian's, through
Playwright): the period shown after a change of current is what `cutfold
period` says, a geometry change changes the preview, an out-of-range value
shows the CLI's message beside its field, the SVG download is byte-identical
to `cutfold build`, the address reproduces the design, and the page logs no
console error and asks for nothing outside 127.0.0.1.

Usage: serve_page.py URL CUTFOLD_BINARY WORK_DIR [SCREENSHOT.png]
Run by tests/serve_browser.rs; exits non-zero with a message on failure.
"""

import subprocess
import sys
import tempfile
import time
from pathlib import Path
from urllib.parse import urlparse

from playwright.sync_api import sync_playwright

URL, CUTFOLD, WORK = sys.argv[1], sys.argv[2], Path(sys.argv[3])
SHOT = sys.argv[4] if len(sys.argv) > 4 else None
FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run",
]


def cli(*args):
    return subprocess.run([CUTFOLD, *args], capture_output=True, text=True)


def check(ok, what):
    if not ok:
        print("FAILED: " + what, file=sys.stderr)
        sys.exit(1)


def field(page, key):
    return page.locator(f'[id="f-{key}"]')


def wait_text(page, element_id, needle, timeout=20000):
    page.wait_for_function(
        "([id, s]) => (document.getElementById(id) || {}).textContent?.includes(s)",
        arg=[element_id, needle], timeout=timeout)


def main():
    console_errors, outside = [], []
    # The one console line a bad value may cause: Chromium logs every 4xx
    # answer as "Failed to load resource"; it is expected (and counted)
    # only while the out-of-range value is entered.
    expected_400 = {"on": False, "seen": 0}

    def on_console(m):
        if m.type != "error":
            return
        if expected_400["on"] and "status of 400" in m.text:
            expected_400["seen"] += 1
        else:
            console_errors.append(m.text)

    with tempfile.TemporaryDirectory() as profile_dir, sync_playwright() as p:
        ctx = p.chromium.launch_persistent_context(
            profile_dir, executable_path="/usr/bin/chromium", headless=True, args=FLAGS,
            viewport={"width": 1400, "height": 900}, accept_downloads=True)

        def on_request(req):
            u = urlparse(req.url)
            if u.scheme in ("http", "https", "ws", "wss") and u.hostname not in ("127.0.0.1", "localhost"):
                outside.append(req.url)

        ctx.on("request", on_request)
        ctx.route(lambda u: urlparse(u).hostname not in (None, "127.0.0.1", "localhost"),
                  lambda route: route.abort())
        page = ctx.new_page()
        page.on("console", on_console)
        page.on("pageerror", lambda e: console_errors.append(str(e)))

        page.goto(URL)
        page.wait_for_selector("#operating-point", timeout=30000)
        check(page.inner_text("#err-global") == "", f"page error: {page.inner_text('#err-global')!r}")
        ref = cli("period").stdout.splitlines()[0].split(": ", 1)[1]
        check(page.inner_text("#headline") == ref, f"reference headline {page.inner_text('#headline')!r} != {ref!r}")
        if SHOT:
            page.wait_for_timeout(300)
            page.screenshot(path=SHOT)

        # The supply current: the period shown is `cutfold period`'s.
        t0 = time.monotonic()
        field(page, "supply.current_a").fill("0.58")
        wait_text(page, "headline", "at 0.580 A")
        took_ms = (time.monotonic() - t0) * 1000
        want = cli("period", "--set", "supply.current_a=0.58").stdout.splitlines()[0].split(": ", 1)[1]
        shown = page.inner_text("#headline")
        check(shown == want, f"headline {shown!r} != cutfold period {want!r}")
        period = want.split("predicted period ")[1].split(" s")[0]
        check(page.inner_text("#period") == f"T = {period} s", f"period {page.inner_text('#period')!r} != {period}")
        print(f"period at 0.58 A: {period} s (as cutfold period); page updated {took_ms:.0f} ms after the change"
              f" ({page.inner_text('#timing')})")

        # A geometry value: the preview changes.
        before = page.evaluate("window.cutfoldState.svg")
        stamp = page.evaluate("document.body.dataset.updated")
        field(page, "parts.frame.wall_width_mm").fill("18")
        page.wait_for_function("s => document.body.dataset.updated !== s", arg=stamp, timeout=20000)
        after = page.evaluate("window.cutfoldState.svg")
        check(after != before and "<svg" in after, "the preview did not change with parts.frame.wall_width_mm")

        # Out of range: the CLI's message beside the field.
        check(not console_errors, f"console errors before any bad value: {console_errors}")
        expected_400["on"] = True
        field(page, "supply.current_a").fill("99")
        err = cli("period", "--set", "supply.current_a=99").stderr.strip().removeprefix("error: ")
        wait_text(page, "err-supply.current_a", "expected a number")
        shown = page.inner_text('[id="err-supply.current_a"]')
        check(shown == err, f"error beside the field {shown!r} != CLI {err!r}")
        stamp = page.evaluate("document.body.dataset.updated")
        field(page, "supply.current_a").fill("0.58")
        page.wait_for_function("s => document.body.dataset.updated !== s", arg=stamp, timeout=20000)
        check(page.inner_text('[id="err-supply.current_a"]') == "", "the error stayed after a good value")
        expected_400["on"] = False

        # The SVG download is what `cutfold build` writes.
        with page.expect_download() as dl:
            page.click("#dl-svg")
        got = WORK / "download.svg"
        dl.value.save_as(got)
        out = WORK / "cli"
        r = cli("build", "templates/oscillator.toml", "--set", "supply.current_a=0.58",
                "--set", "parts.frame.wall_width_mm=18", "--format", "svg", "-o", str(out))
        check(r.returncode == 0, r.stderr)
        check(got.read_bytes() == (out / "oscillator.svg").read_bytes(), "downloaded SVG differs from cutfold build")

        # The address reproduces the design.
        link = page.url
        check("supply.current_a%3D0.58" in link or "supply.current_a=0.58" in link, f"settings not in the address: {link}")
        svg, headline = page.evaluate("window.cutfoldState.svg"), page.inner_text("#headline")
        again = ctx.new_page()
        again.on("console", on_console)
        again.on("pageerror", lambda e: console_errors.append(str(e)))
        again.goto(link)
        again.wait_for_selector("#operating-point", timeout=30000)
        check(again.evaluate("window.cutfoldState.svg") == svg, "the reloaded page shows another sheet")
        check(again.inner_text("#headline") == headline, "the reloaded page shows another prediction")
        check(field(again, "supply.current_a").input_value() == "0.58", "the reloaded form lost the current")

        # The folded view turns when dragged.
        box = again.locator("#folded").bounding_box()
        before = again.evaluate("document.getElementById('folded').toDataURL()")
        again.mouse.move(box["x"] + 100, box["y"] + 100)
        again.mouse.down()
        again.mouse.move(box["x"] + 180, box["y"] + 140, steps=5)
        again.mouse.up()
        check(again.evaluate("document.getElementById('folded').toDataURL()") != before, "dragging did not rotate the folded view")
        ctx.close()

    check(not console_errors, f"console errors: {console_errors}")
    check(not outside, f"requests outside 127.0.0.1: {outside}")
    print("browser: all checks passed, no console errors (besides the 400 answer to the out-of-range value),"
          " no request outside 127.0.0.1")


main()
