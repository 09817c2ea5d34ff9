"""Open a self-contained HTML report in headless Chromium and report what a reader would see.

Used by the report tests of every job (sweep, reproduction, flight-vs-sim) as
``from html_check import open_report``. Chromium and ChromeDriver are Debian's (``chromium``,
``chromium-driver``; ``.ci/run`` installs them); the driver is named explicitly, so Selenium never
looks for or downloads one. The browser runs with networking features off, as a report must need
no network.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"


@dataclass(frozen=True)
class PageCheck:
    """What the page showed: images in the DOM, how many loaded, console messages (level, text)."""

    images: int
    images_loaded: int
    console: tuple[tuple[str, str], ...]
    title: str

    @property
    def console_errors(self) -> list[str]:
        return [text for level, text in self.console if level in ("SEVERE", "ERROR")]


def chromium_available() -> bool:
    """True when the Debian Chromium and ChromeDriver are installed."""
    return shutil.which(CHROMIUM) is not None and shutil.which(CHROMEDRIVER) is not None


def open_report(path: Path, timeout_s: float = 60.0) -> PageCheck:
    """Load ``path`` (an HTML file) headless and count the loaded images and console errors."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for arg in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-dev-shm-usage",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
    ):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)
    try:
        driver.set_page_load_timeout(timeout_s)
        driver.get(Path(path).resolve().as_uri())
        images, loaded = driver.execute_script(
            "const im = Array.from(document.images);"
            "return [im.length, im.filter(i => i.complete && i.naturalWidth > 0).length];"
        )
        console = tuple(
            (e.get("level", ""), e.get("message", "")) for e in driver.get_log("browser")
        )
        return PageCheck(int(images), int(loaded), console, driver.title)
    finally:
        driver.quit()
