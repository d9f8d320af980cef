#!/usr/bin/env python3
"""Opens a page written by `headclone web` in headless Chromium and works its controls, as the
web test (web_page_test.cc) asks: serves the page folder on 127.0.0.1 (a free port), drives
Chromium through the DevTools protocol (a minimal WebSocket client: the standard library has
none), and takes screenshots of the page as loaded, with a morph slider moved to 1, after a clip
played, with the clip scrubbed to its middle, and with the clip's middle asked for in the
address (?clip=0&t=...); also opens an address naming a target the head has not. Prints a JSON summary on stdout:
{"status", "report", "console_errors", "console_warnings", "screenshots": {step: png}}.

Usage: page_check.py PAGE_DIR OUT_DIR TARGET_NAME
"""

import base64
import functools
import http.server
import json
import os
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

WIDTH, HEIGHT = 800, 600
TIMEOUT_S = 40


class DevTools:
    """One DevTools WebSocket connection: commands in, results and events out."""

    def __init__(self, ws_url):
        host_port, path = ws_url[len("ws://"):].split("/", 1)
        host, port = host_port.split(":")
        self.sock = socket.create_connection((host, int(port)), timeout=TIMEOUT_S)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((f"GET /{path} HTTP/1.1\r\nHost: {host_port}\r\nUpgrade: websocket\r\n"
                           f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n"
                           "Sec-WebSocket-Version: 13\r\n\r\n").encode())
        reply = b""
        while b"\r\n\r\n" not in reply:
            reply += self.sock.recv(4096)
        head, self.buffer = reply.split(b"\r\n\r\n", 1)
        if b" 101 " not in head.split(b"\r\n")[0]:
            raise RuntimeError("DevTools refused the WebSocket: " + head.decode(errors="replace"))
        self.next_id = 0
        self.events = []

    def _read(self, n):
        while len(self.buffer) < n:
            chunk = self.sock.recv(1 << 16)
            if not chunk:
                raise RuntimeError("DevTools closed the connection")
            self.buffer += chunk
        data, self.buffer = self.buffer[:n], self.buffer[n:]
        return data

    def _receive(self):
        """One whole message (fragments joined; the browser sends unmasked frames)."""
        message = b""
        while True:
            b0, b1 = self._read(2)
            length = b1 & 0x7F
            if length == 126:
                length = struct.unpack(">H", self._read(2))[0]
            elif length == 127:
                length = struct.unpack(">Q", self._read(8))[0]
            message += self._read(length)
            if b0 & 0x80:  # FIN
                return json.loads(message)

    def _send(self, text):
        data = text.encode()
        mask = os.urandom(4)
        header = bytes([0x81])  # FIN, text
        if len(data) < 126:
            header += bytes([0x80 | len(data)])
        elif len(data) < 1 << 16:
            header += bytes([0x80 | 126]) + struct.pack(">H", len(data))
        else:
            header += bytes([0x80 | 127]) + struct.pack(">Q", len(data))
        masked = bytes(c ^ mask[i % 4] for i, c in enumerate(data))
        self.sock.sendall(header + mask + masked)

    def call(self, method, **params):
        """Sends a command and waits for its result; events met on the way are kept."""
        self.next_id += 1
        self._send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            message = self._receive()
            if message.get("id") == self.next_id:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error']}")
                return message.get("result", {})
            self.events.append(message)

    def wait_event(self, method):
        """Waits for the event `method` (also one that came in before)."""
        while True:
            for i, event in enumerate(self.events):
                if event.get("method") == method:
                    return self.events.pop(i)
            self.events.append(self._receive())

    def evaluate(self, expression):
        """The value of a JavaScript expression (promises awaited)."""
        result = self.call("Runtime.evaluate", expression=expression, awaitPromise=True,
                           returnByValue=True)
        if "exceptionDetails" in result:
            raise RuntimeError(f"{expression}: {result['exceptionDetails']}")
        return result["result"].get("value")


def serve(folder):
    """A quiet http server of `folder` on 127.0.0.1 at a free port, in a thread."""
    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass
    server = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), functools.partial(Quiet, directory=folder))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server


def start_chromium(profile):
    """Headless Chromium with WebGL on SwiftShader; its DevTools WebSocket address."""
    args = ["chromium", "--headless", "--no-sandbox", "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader", "--no-first-run", "--disable-gpu-sandbox",
            f"--window-size={WIDTH},{HEIGHT}", "--hide-scrollbars",
            "--remote-debugging-port=0", f"--user-data-dir={profile}", "about:blank"]
    browser = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    port_file = os.path.join(profile, "DevToolsActivePort")
    deadline = time.time() + TIMEOUT_S
    while time.time() < deadline:
        if os.path.exists(port_file):
            lines = open(port_file).read().split("\n")
            if len(lines) >= 2 and lines[1]:
                return browser, int(lines[0])
        time.sleep(0.05)
    browser.kill()
    raise RuntimeError("chromium did not start its DevTools server")


def new_tab(port):
    """Opens a blank tab and returns its WebSocket address."""
    request = urllib.request.Request(f"http://127.0.0.1:{port}/json/new?about:blank",
                                     method="PUT")
    with urllib.request.urlopen(request, timeout=TIMEOUT_S) as reply:
        return json.load(reply)["webSocketDebuggerUrl"]


# JavaScript helpers run in the page.
WAIT_READY = """new Promise((resolve) => {
  const check = () => {
    const status = document.documentElement.dataset.status;
    if (status) resolve(status); else setTimeout(check, 50);
  };
  check();
})"""
FRAMES = "new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r(true))))"


def set_range(selector, value):
    """Moves a range input as a user does: its value, then an input event."""
    return f"""(() => {{
  const input = document.querySelector({json.dumps(selector)});
  input.value = {value};
  input.dispatchEvent(new Event('input', {{ bubbles: true }}));
  return Number(input.value);
}})()"""


def console_messages(events):
    """Console errors and warnings, exceptions and browser log errors among DevTools events."""
    errors, warnings = [], []
    for event in events:
        method, params = event.get("method"), event.get("params", {})
        if method == "Runtime.consoleAPICalled":
            text = " ".join(str(a.get("value", a.get("description", ""))) for a in params["args"])
            if params["type"] == "error":
                errors.append(text)
            elif params["type"] == "warning":
                warnings.append(text)
        elif method == "Runtime.exceptionThrown":
            details = params["exceptionDetails"]
            errors.append(details.get("exception", {}).get("description", details.get("text")))
        elif method == "Log.entryAdded" and params["entry"]["level"] == "error":
            errors.append(params["entry"]["text"] + " " + params["entry"].get("url", ""))
    return errors, warnings


def run(page_dir, out_dir, target):
    os.makedirs(out_dir, exist_ok=True)
    server = serve(page_dir)
    profile = tempfile.mkdtemp(prefix="headclone-chromium-")
    browser, port = start_chromium(profile)
    shots = {}
    try:
        tab = DevTools(new_tab(port))
        for domain in ("Page", "Runtime", "Log"):
            tab.call(f"{domain}.enable")
        url = f"http://127.0.0.1:{server.server_address[1]}/index.html"

        def open_page(query):
            """Loads the page with `query`; its data-status once it has drawn the head."""
            tab.call("Page.navigate", url=url + query)
            tab.wait_event("Page.loadEventFired")
            return tab.evaluate(WAIT_READY)

        status = open_page("")
        report = json.loads(tab.evaluate("document.documentElement.dataset.report || '{}'"))

        def shot(step):
            tab.evaluate(FRAMES)
            png = tab.call("Page.captureScreenshot", format="png")["data"]
            path = os.path.join(out_dir, step + ".png")
            with open(path, "wb") as f:
                f.write(base64.b64decode(png))
            shots[step] = path

        if status == "ready":
            shot("loaded")
            tab.evaluate(set_range(f'[id="target-{target}"]', 1))
            shot("target")
            tab.evaluate("document.getElementById('reset-targets').click()")
            # Play clip 0 for a moment, pause it, then scrub it to its middle.
            tab.evaluate("document.querySelector('.clip button').click()")
            time.sleep(0.6)
            tab.evaluate("document.querySelector('.clip button').click()")
            shot("played")
            tab.evaluate(set_range(".clip input[type=range]",
                                   "document.querySelector('.clip input[type=range]').max / 2"))
            shot("scrubbed")
            # What the page says its state is after the steps.
            report["scrub_time"] = tab.evaluate("document.querySelector('.clip output').value")
            report["button"] = tab.evaluate("document.querySelector('.clip button').textContent")
        errors, warnings = console_messages(tab.events)
        if status == "ready":
            # The same state from the address, and an address asking for a target there is not.
            open_page(f"?clip=0&t={report['clips'][0]['duration'] / 2}")
            shot("linked")
            report["bad_link_status"] = open_page("?target=no_such_target")
            report["bad_link_message"] = tab.evaluate(
                "document.getElementById('message').textContent")
        return {"status": status, "report": report, "console_errors": errors,
                "console_warnings": warnings, "screenshots": shots}
    finally:
        browser.kill()
        browser.wait()
        server.shutdown()
        shutil.rmtree(profile, ignore_errors=True)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    print(json.dumps(run(sys.argv[1], sys.argv[2], sys.argv[3]), indent=1))
