"""Screenshot of a ccatmd recording in the Rerun web viewer, headless (Chromium, software GL).

Usage: python scripts/screenshot_recording.py FILE.rrd OUT.png [--wait 25]
Needs Debian's chromium (apt install chromium) and playwright (pip install playwright; it drives
that chromium, nothing is downloaded). Binds everything to 127.0.0.1.
"""
from __future__ import annotations

import argparse
import os
import shutil
import signal
import subprocess
import sys
import time
import urllib.request


def _wait_http(url, timeout=30.0):
    t0 = time.time()
    while time.time() - t0 < timeout:
        try:
            urllib.request.urlopen(url, timeout=1)
            return True
        except Exception:
            time.sleep(0.3)
    return False


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("rrd")
    ap.add_argument("out")
    ap.add_argument("--wait", type=float, default=100.0, help="seconds to let the viewer load and render")
    ap.add_argument("--web-port", type=int, default=9090)
    ap.add_argument("--grpc-port", type=int, default=9876)
    ap.add_argument("--size", default="1700,1000")
    a = ap.parse_args()
    from validation.recording import rerun_executable
    rerun = rerun_executable()
    chrome = shutil.which("chromium") or shutil.which("chromium-browser")
    if not rerun or not chrome:
        sys.exit("needs the rerun CLI (rerun-sdk) and chromium")
    srv = subprocess.Popen([rerun, "--serve-web", "--bind", "127.0.0.1", "--web-viewer-port", str(a.web_port),
                            "--port", str(a.grpc_port), a.rrd], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           start_new_session=True)
    try:
        if not _wait_http(f"http://127.0.0.1:{a.web_port}"):
            sys.exit("the web viewer did not come up")
        url = f"http://127.0.0.1:{a.web_port}/?url=rerun%2Bhttp://127.0.0.1:{a.grpc_port}/proxy"
        w, h = (int(x) for x in a.size.split(","))
        from playwright.sync_api import sync_playwright
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=chrome, headless=True, args=[
                "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist",
                "--enable-webgl", "--disable-background-networking", "--disable-component-update", "--disable-sync",
                "--no-first-run", "--disable-quic"])
            page = browser.new_page(viewport={"width": w, "height": h})
            page.on("console", lambda m: print(f"console: {m.text}", file=sys.stderr) if m.type == "error" else None)
            page.goto(url)
            page.wait_for_timeout(int(a.wait * 1000))
            page.screenshot(path=a.out, timeout=180000)
            browser.close()
        print(a.out)
    finally:
        os.killpg(srv.pid, signal.SIGTERM)


if __name__ == "__main__":
    main()
