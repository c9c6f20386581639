"""Open a page in real headless Chromium through the DevTools protocol (websocket-client).

``open_page(path)`` starts Debian's ``chromium`` with a private profile and a DevTools port,
attaches to a blank tab *before* navigating (so no console message of the load is missed),
loads the file, and returns what the tests check: console messages and exceptions, the result
of a JavaScript probe, and a full-page PNG screenshot.
"""
from __future__ import annotations

import base64
import json
import shutil
import socket
import subprocess
import tempfile
import time
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path

import websocket

BROWSERS = ("chromium", "chromium-browser", "google-chrome")


def find_browser() -> str | None:
    for name in BROWSERS:
        path = shutil.which(name)
        if path:
            return path
    return None


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@dataclass
class PageRun:
    console: list[dict] = field(default_factory=list)      # {"level", "text"}
    exceptions: list[str] = field(default_factory=list)
    probe: object = None
    screenshot: Path | None = None

    @property
    def errors(self) -> list[str]:
        return [m["text"] for m in self.console if m["level"] in ("error", "assert")] + self.exceptions


class _CDP:
    def __init__(self, ws_url: str):
        self.ws = websocket.create_connection(ws_url, timeout=60, suppress_origin=True)
        self.next_id = 0
        self.events: list[dict] = []

    def call(self, method: str, **params):
        self.next_id += 1
        my = self.next_id
        self.ws.send(json.dumps({"id": my, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == my:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            self.events.append(msg)

    def wait_event(self, method: str, timeout: float):
        end = time.monotonic() + timeout
        for ev in self.events:
            if ev.get("method") == method:
                return ev
        while time.monotonic() < end:
            self.ws.settimeout(max(0.1, end - time.monotonic()))
            try:
                msg = json.loads(self.ws.recv())
            except websocket.WebSocketTimeoutException:
                break
            self.events.append(msg)
            if msg.get("method") == method:
                return msg
        raise TimeoutError(f"no {method} within {timeout} s")

    def close(self):
        self.ws.close()


def open_page(page: Path, probe_js: str, screenshot: Path, width: int = 1400, timeout: float = 90.0,
              ready_js: str = "true") -> PageRun:
    """Load ``page`` in headless Chromium, wait until ``ready_js`` is true (polled, at most
    ``timeout`` s), run ``probe_js`` (an expression returning JSON-able data) and save a
    full-page screenshot to ``screenshot``."""
    browser = find_browser()
    if browser is None:
        raise FileNotFoundError("no chromium on PATH (.ci/run installs Debian's chromium)")
    port = _free_port()
    profile = tempfile.mkdtemp(prefix="ds-chromium-")
    # software WebGL (SwiftShader) for the 3-D trajectory: there is no GPU in CI
    args = [browser, "--headless=new", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader", "--no-first-run", "--no-default-browser-check",
            "--disable-extensions", f"--user-data-dir={profile}", f"--remote-debugging-port={port}",
            f"--window-size={width},1000", "about:blank"]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    run = PageRun()
    try:
        ws_url = None
        end = time.monotonic() + 30
        while time.monotonic() < end and ws_url is None:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=2) as r:
                    pages = [t for t in json.load(r) if t.get("type") == "page"]
                if pages:
                    ws_url = pages[0]["webSocketDebuggerUrl"]
            except OSError:
                time.sleep(0.2)
        if ws_url is None:
            raise TimeoutError("chromium's DevTools endpoint did not come up")
        cdp = _CDP(ws_url)
        try:
            cdp.call("Runtime.enable")
            cdp.call("Log.enable")
            cdp.call("Page.enable")
            cdp.call("Emulation.setDeviceMetricsOverride", width=width, height=1000, deviceScaleFactor=1, mobile=False)
            cdp.call("Page.navigate", url=Path(page).resolve().as_uri())
            cdp.wait_event("Page.loadEventFired", timeout)
            # plotly finishes some of its drawing in animation frames after the load event
            end = time.monotonic() + timeout
            while time.monotonic() < end:
                ok = cdp.call("Runtime.evaluate", expression=f"!!({ready_js})", returnByValue=True)
                if ok.get("result", {}).get("value"):
                    break
                time.sleep(0.25)
            time.sleep(0.5)
            res = cdp.call("Runtime.evaluate", expression=probe_js, returnByValue=True, awaitPromise=True)
            run.probe = res.get("result", {}).get("value")
            metrics = cdp.call("Page.getLayoutMetrics")
            size = metrics.get("cssContentSize") or metrics["contentSize"]
            shot = cdp.call("Page.captureScreenshot", format="png", captureBeyondViewport=True,
                            clip=dict(x=0, y=0, width=size["width"], height=size["height"], scale=0.6))
            screenshot = Path(screenshot)
            screenshot.parent.mkdir(parents=True, exist_ok=True)
            screenshot.write_bytes(base64.b64decode(shot["data"]))
            run.screenshot = screenshot
            for ev in cdp.events:
                m, p = ev.get("method"), ev.get("params", {})
                if m == "Runtime.consoleAPICalled":
                    text = " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", []))
                    run.console.append({"level": p.get("type"), "text": text})
                elif m == "Log.entryAdded":
                    e = p.get("entry", {})
                    run.console.append({"level": e.get("level"), "text": f"{e.get('source')}: {e.get('text')} {e.get('url', '')}"})
                elif m == "Runtime.exceptionThrown":
                    d = p.get("exceptionDetails", {})
                    run.exceptions.append(d.get("exception", {}).get("description") or d.get("text", "exception"))
        finally:
            cdp.close()
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
        shutil.rmtree(profile, ignore_errors=True)
    return run
