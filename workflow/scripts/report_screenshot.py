"""Screenshot of the report's first screen in headless Chromium: what a reader sees first.

``python workflow/scripts/report_screenshot.py [report.html] [build/report-first-screen.png]``
(``make report-screenshot``).  Needs Debian's ``chromium`` (``apt-get install chromium``);
the report is a single HTML file whose pages are drawn by JavaScript, so Chromium is
given a few seconds of virtual time before the picture is taken.  With ``--dom`` the
rendered page's text is printed instead (what the first page says, for a test).
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars", "--virtual-time-budget=8000"]


def chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    raise SystemExit("report_screenshot: no Chromium found (Debian: apt-get install chromium)")


def render(report: Path, out: Path | None, size=(1280, 900), dom: bool = False) -> str:
    """Screenshot ``report`` into ``out`` (PNG), or return its rendered DOM if ``dom``."""
    if not report.is_file():
        raise SystemExit(f"report_screenshot: {report} does not exist (make report)")
    with tempfile.TemporaryDirectory() as profile:
        cmd = [chromium(), *FLAGS, f"--user-data-dir={profile}", f"--window-size={size[0]},{size[1]}"]
        if dom:
            cmd.append("--dump-dom")
        else:
            out.parent.mkdir(parents=True, exist_ok=True)
            cmd.append(f"--screenshot={out.resolve()}")
        res = subprocess.run([*cmd, report.resolve().as_uri()], capture_output=True, text=True, timeout=120)
    if res.returncode != 0:
        raise SystemExit(f"report_screenshot: chromium failed ({res.returncode}):\n{res.stderr[-2000:]}")
    return res.stdout


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("report", nargs="?", default="report.html", type=Path)
    ap.add_argument("png", nargs="?", default="build/report-first-screen.png", type=Path)
    ap.add_argument("--dom", action="store_true", help="print the rendered page instead")
    a = ap.parse_args(argv)
    if a.dom:
        sys.stdout.write(render(a.report, None, dom=True))
    else:
        render(a.report, a.png)
        print(f"wrote {a.png}")


if __name__ == "__main__":
    main()
