"""Headless Chromium for page tests, driven by Playwright through the system browser.

Debian's ``chromium`` (the real binary ``/usr/lib/chromium/chromium``; ``/usr/bin/chromium``
is a wrapper script), WebGL in software (SwiftShader), no browser download. A test
that needs it is skipped, saying why, only where Chromium is missing; with ``CI`` set
it fails instead (``.ci/run`` installs ``chromium``). Every request other than
``file:``, ``data:`` and ``blob:`` is refused and recorded: the pages must work offline.
"""

from __future__ import annotations

import contextlib
import os
import shutil
from dataclasses import dataclass, field

import pytest

CHROMIUM_BINARY = "/usr/lib/chromium/chromium"
FLAGS = ["--no-sandbox", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--no-first-run", "--disable-quic"]
LOCAL_SCHEMES = ("file:", "data:", "blob:")


def chromium() -> str:
    """The Chromium binary, or skip (fail in CI) where it is missing."""
    found = CHROMIUM_BINARY if os.access(CHROMIUM_BINARY, os.X_OK) else shutil.which("chromium")
    if found is None:
        if os.environ.get("CI"):
            pytest.fail("Chromium is missing in CI: .ci/run must install Debian's chromium")
        pytest.skip("Chromium is not installed (apt-get install chromium); the page check needs it")
    return found


@dataclass
class PageLog:
    """What a page said and asked for: console errors, uncaught exceptions, refused requests."""

    errors: list[str] = field(default_factory=list)
    refused: list[str] = field(default_factory=list)


@contextlib.contextmanager
def offline_page(width: int = 1400, height: int = 900):
    """``(page, log)``: a fresh Chromium page with the network refused."""
    from playwright.sync_api import sync_playwright

    binary = chromium()
    log = PageLog()
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=binary, args=FLAGS, headless=True)
        try:
            context = browser.new_context(viewport={"width": width, "height": height})

            def route(request_route):
                url = request_route.request.url
                if url.startswith(LOCAL_SCHEMES):
                    return request_route.continue_()
                log.refused.append(url)
                return request_route.abort()

            context.route("**/*", route)
            page = context.new_page()
            page.on("console", lambda message: log.errors.append(f"console: {message.text}")
                    if message.type == "error" else None)
            page.on("pageerror", lambda error: log.errors.append(f"pageerror: {error}"))
            yield page, log
        finally:
            browser.close()
