"""Every page of the built book loads in headless Chromium without an uncaught JavaScript error (a SyntaxError from
a name declared twice, a script that throws): ``make book`` runs this where Chromium is installed. (Headless Chromium
logs no console line for a missing script; ``check_book_offline.py`` checks that every local file a page loads
exists.)

    python tests/check_book_js.py book/_build/html

Serves the folder on a local port, as a browser would see the published site, opens each page with
``chromium --headless --enable-logging=stderr`` and reads the console lines Chromium logs. Exits 1, listing page and
message, if any page raises one; exits 0 with a note if no Chromium is found (Debian: ``apt-get install chromium``).
"""
from __future__ import annotations

import functools
import http.server
import re
import shutil
import subprocess
import sys
import threading
from pathlib import Path

BROWSERS = ("chromium", "chromium-browser", "google-chrome", "chrome")
CONSOLE = re.compile(r':CONSOLE[^\]]*\] "(.*)", source: (\S+)')


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):  # one line per request would bury the errors
        pass


def browser() -> str | None:
    return next((path for path in map(shutil.which, BROWSERS) if path), None)


def page_errors(executable: str, url: str, timeout: float = 60.0) -> list[str]:
    """The uncaught errors that Chromium's console reports while ``url`` loads and runs its scripts for 3 s; a page
    that does not finish within ``timeout`` seconds is one error too."""
    try:
        done = subprocess.run([executable, "--headless=new", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr",
                               "--v=0", "--virtual-time-budget=3000", "--dump-dom", url],
                              capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return [f"did not finish loading within {timeout:g} s"]
    return [f"{message} ({source})" for message, source in CONSOLE.findall(done.stderr) if "Uncaught" in message]


def main(root: Path) -> int:
    executable = browser()
    if executable is None:
        print("check_book_js: no Chromium on this machine, pages not opened (apt-get install chromium)")
        return 0
    pages = sorted(root.rglob("*.html"))
    if not pages:
        print(f"check_book_js: no pages under {root}: build the book first (make book)")
        return 1
    handler = functools.partial(QuietHandler, directory=str(root))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        found = [f"{page.relative_to(root)}: {error}" for page in pages
                 for error in page_errors(executable, f"http://127.0.0.1:{server.server_port}/"
                                                      f"{page.relative_to(root).as_posix()}")]
    finally:
        server.shutdown()
    for line in found:
        print(line)
    print(f"check_book_js: {len(pages)} pages opened in {Path(executable).name}, {len(found)} JavaScript errors")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1] if len(sys.argv) > 1 else "book/_build/html")))
