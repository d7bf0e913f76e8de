"""Open report.html in headless Chromium: every image decodes, no console errors, a screenshot."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from tests.report.test_report import finished  # noqa: F401  (the module-scoped run)

pytestmark = pytest.mark.browser


def _driver(tmp_path: Path):  # type: ignore[no-untyped-def]
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    chromedriver = shutil.which("chromedriver")
    if chromium is None or chromedriver is None:
        pytest.skip(
            "headless Chromium is not installed (Debian: apt-get install chromium chromium-driver); "
            ".ci/run installs it"
        )
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        pytest.skip("selenium is not installed (pip install -e '.[dev]')")
    opts = webdriver.ChromeOptions()
    opts.binary_location = chromium
    for flag in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={tmp_path / 'profile'}",
        "--window-size=1200,900",
    ):
        opts.add_argument(flag)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    try:
        return webdriver.Chrome(service=Service(chromedriver), options=opts)
    except Exception as exc:  # a broken local install: say so rather than fail obscurely
        pytest.skip(f"Chromium could not start: {exc}")


def test_report_opens_from_disk_with_every_image_decoded(finished: Path, tmp_path: Path) -> None:  # noqa: F811
    driver = _driver(tmp_path)
    try:
        driver.get((finished / "report" / "report.html").resolve().as_uri())
        images = driver.execute_script(
            "return Array.from(document.images).map(i => [i.complete, i.naturalWidth, i.naturalHeight]);"
        )
        assert len(images) == 7  # six figures (robustness included) and the animation
        assert all(done and w > 0 and h > 0 for done, w, h in images)
        errors = [e for e in driver.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
        assert errors == []
        shot = tmp_path / "report.png"
        assert driver.save_screenshot(str(shot))
        assert shot.stat().st_size > 10_000
    finally:
        driver.quit()
