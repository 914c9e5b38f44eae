#!/usr/bin/python3
"""The viewer in a real browser (headless Chromium), one CTest each:

  viewer_test.py replay   a short lockstep run, replayed by `viewer --replay`:
                          the page draws every vehicle moving, reports no
                          error, a screenshot lands in the run folder; bad
                          and idle requests leave the viewer serving
  viewer_test.py live     a short process run with `scripts/experiment --view`:
                          the page shows every vehicle updating while the
                          fleet runs, the browser is killed mid-run and bad
                          requests arrive, and the fleet meets its bounds

What the page drew comes from the page itself: it reports its frames, each
vehicle's pose updates and every error it saw to the viewer over its
WebSocket, and the viewer's /status shows the last report of every page.
Over the DevTools Protocol the page must log no console message, exception
or error entry (it writes none by design), and the screenshot is taken
there once every vehicle has been drawn.
Everything runs on loopback; every process and browser started here is
stopped, and the temporary folder removed.
"""
import base64
import json
import os
import pathlib
import re
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

ROOT = pathlib.Path(__file__).resolve().parent.parent
EXPERIMENT = ROOT / "scripts" / "experiment"
BIN = pathlib.Path(os.environ.get("DRHC_BIN", ROOT / "build" / "bin"))
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"


def check(cond, what):
    if not cond:
        raise AssertionError(what)


def get(url, timeout=5):
    with urllib.request.urlopen(url, timeout=timeout) as r:
        return r.status, r.read()


def status(base):
    return json.loads(get(base + "status")[1])


class Page:
    """Headless Chromium on url, in its own session (stopped as a group), and
    a DevTools Protocol connection to its page: console messages and
    exceptions as they happen (and those logged before it connected), and
    screenshots on demand."""

    def __init__(self, url, tmp, name):
        self.profile = tmp / f"{name}-profile"
        self.log = tmp / f"{name}.log"
        # No background connections (update checks, sync, QUIC probes): the
        # machine's network is closed and the page needs only loopback.
        argv = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                "--disable-quic", "--disable-background-networking", "--disable-component-update",
                "--disable-sync", "--user-data-dir=" + str(self.profile), "--remote-debugging-port=0",
                "--window-size=1400,900", "--hide-scrollbars", url]
        self.proc = subprocess.Popen(argv, stdout=open(self.log, "w"), stderr=subprocess.STDOUT,
                                     start_new_session=True)
        self.messages = []  # console calls, exceptions and log entries of level error or warning
        port = self._devtools_port()
        deadline = time.time() + 20
        target = None
        while target is None and time.time() < deadline:
            pages = json.loads(get(f"http://127.0.0.1:{port}/json/list")[1])
            target = next((t for t in pages if t["type"] == "page" and t["url"].startswith(url.split("?")[0])), None)
            time.sleep(0.1)
        check(target, f"Chromium shows no page at {url}")
        self.ws = _WebSocket(target["webSocketDebuggerUrl"])
        self.next_id = 0
        for method in ("Runtime.enable", "Log.enable", "Page.enable"):
            self.call(method)

    def _devtools_port(self):
        f = self.profile / "DevToolsActivePort"
        deadline = time.time() + 20
        while time.time() < deadline:
            if f.exists() and f.read_text().strip():
                return int(f.read_text().split()[0])
            check(self.proc.poll() is None, f"Chromium exited {self.proc.returncode}: see {self.log}")
            time.sleep(0.05)
        raise AssertionError(f"Chromium wrote no DevToolsActivePort: see {self.log}")

    def call(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            m = json.loads(self.ws.recv())
            if m.get("id") == self.next_id:
                check("error" not in m, f"{method}: {m.get('error')}")
                return m.get("result", {})
            self._event(m)

    def _event(self, m):
        method, p = m.get("method"), m.get("params", {})
        if method == "Runtime.consoleAPICalled":
            self.messages.append(f"console.{p['type']}: " + " ".join(str(a.get("value", a.get("description")))
                                                                      for a in p.get("args", [])))
        elif method == "Runtime.exceptionThrown":
            self.messages.append("exception: " + p["exceptionDetails"].get("text", "") + " " +
                                 str(p["exceptionDetails"].get("exception", {}).get("description", "")))
        elif method == "Log.entryAdded" and p["entry"]["level"] in ("error", "warning"):
            self.messages.append(f"log {p['entry']['level']}: {p['entry']['text']} ({p['entry'].get('url', '')})")

    def pump(self, seconds):
        """Takes the page's events for a while."""
        self.ws.sock.settimeout(0.1)
        deadline = time.time() + seconds
        while time.time() < deadline:
            try:
                self._event(json.loads(self.ws.recv()))
            except socket.timeout:
                pass
        self.ws.sock.settimeout(10)

    def screenshot(self, path):
        data = base64.b64decode(self.call("Page.captureScreenshot", format="png")["data"])
        path.write_bytes(data)
        check(len(data) > 10_000, f"a {len(data)} B screenshot at {path}")

    def stop(self, sig=signal.SIGTERM):
        kill(self.proc, sig)


class _WebSocket:
    """The client side of RFC 6455, enough for the DevTools Protocol: text
    frames out (masked), text frames in (fragmented or not)."""

    def __init__(self, url):
        m = re.match(r"ws://([^:/]+):(\d+)(/.*)", url)
        self.sock = socket.create_connection((m.group(1), int(m.group(2))), timeout=10)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((f"GET {m.group(3)} HTTP/1.1\r\nHost: {m.group(1)}:{m.group(2)}\r\n"
                           f"Upgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n"
                           "Sec-WebSocket-Version: 13\r\n\r\n").encode())
        reply = b""
        while b"\r\n\r\n" not in reply:
            chunk = self.sock.recv(4096)
            check(chunk, "the DevTools WebSocket closed during its handshake")
            reply += chunk
        check(reply.startswith(b"HTTP/1.1 101"), f"DevTools refused the WebSocket: {reply[:80]!r}")
        self.buf = reply.split(b"\r\n\r\n", 1)[1]

    def send(self, text):
        data = text.encode()
        n = len(data)
        head = bytes([0x81]) + (bytes([0x80 | n]) if n < 126 else
                                bytes([0x80 | 126]) + struct.pack(">H", n) if n < 65536 else
                                bytes([0x80 | 127]) + struct.pack(">Q", n))
        mask = os.urandom(4)
        self.sock.sendall(head + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(data)))

    def _read(self, n):
        while len(self.buf) < n:
            chunk = self.sock.recv(65536)
            check(chunk, "the DevTools WebSocket closed")
            self.buf += chunk
        out, self.buf = self.buf[:n], self.buf[n:]
        return out

    def recv(self):
        parts = []
        while True:
            b0, b1 = self._read(2)
            n = b1 & 0x7F
            if n == 126:
                n = struct.unpack(">H", self._read(2))[0]
            elif n == 127:
                n = struct.unpack(">Q", self._read(8))[0]
            payload = self._read(n)
            if b0 & 0x0F in (0x1, 0x0):
                parts.append(payload)
                if b0 & 0x80:
                    return b"".join(parts).decode()


def kill(p, sig=signal.SIGTERM):
    if p.poll() is None:
        try:
            os.killpg(p.pid, sig)
        except ProcessLookupError:
            pass
        try:
            p.wait(timeout=5)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


def wait_for_report(base, vehicles, min_updates, timeout_s):
    """The first page's report once every vehicle has min_updates pose
    updates drawn (or the last report at the timeout)."""
    deadline = time.time() + timeout_s
    report = {}
    while time.time() < deadline:
        pages = status(base)["pages"]
        if pages:
            report = next(iter(pages.values()))["report"]
            ups = report.get("updates", {})
            if all(ups.get(str(v), 0) >= min_updates for v in vehicles):
                return report
        time.sleep(0.25)
    raise AssertionError(f"the page did not draw every vehicle {min_updates} times: {report}")


def raw(host, port, data, read=True):
    """data over a fresh TCP connection; the reply's first line (or '')."""
    with socket.create_connection((host, port), timeout=5) as s:
        s.sendall(data)
        if not read:
            return ""
        try:
            return s.recv(4096).split(b"\r\n", 1)[0].decode(errors="replace")
        except (ConnectionResetError, socket.timeout):
            return ""


def hostile_requests(base):
    """Bad, oversized, wrong-method and idle requests: each gets its answer
    (or the door), and the viewer goes on serving. Returns how many it
    should count as bad."""
    host, port = re.match(r"http://([\d.]+):(\d+)/", base).groups()
    port = int(port)
    idle = socket.create_connection((host, port), timeout=5)  # says nothing, stays open
    check(raw(host, port, b"GARBAGE\r\n\r\n").startswith("HTTP/1.1 400"), "garbage not refused")
    big = b"GET / HTTP/1.1\r\nHost: x\r\nX-Big: " + b"a" * 40_000 + b"\r\n\r\n"
    check(raw(host, port, big).startswith("HTTP/1.1 400"), "an oversized header was not refused")
    check(raw(host, port, b"POST /status HTTP/1.1\r\nHost: x\r\nContent-Length: 2\r\n\r\n{}")
          .startswith("HTTP/1.1 405"), "POST was not refused")
    check(raw(host, port, b"GET /../../etc/passwd HTTP/1.1\r\nHost: x\r\n\r\n").startswith("HTTP/1.1 404"),
          "a path outside the site was served")
    upgrade = (b"GET /other HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
               b"Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n")
    check(raw(host, port, upgrade).startswith("HTTP/1.1 404"), "a WebSocket off /ws was accepted")
    raw(host, port, b"GET / HTTP/1.1\r\nHost: x\r\n", read=False)  # cut off mid-request
    code, body = get(base + "status")
    check(code == 200, "the viewer stopped answering after bad requests")
    idle.close()
    return 2  # POST and the unknown path reach the app; the rest end in the parser


def test_replay(tmp):
    run = tmp / "run"
    r = subprocess.run([str(EXPERIMENT), "hovercraft_formation_3", "--lockstep", "--duration", "4",
                        "--out", str(run)], capture_output=True, text=True)
    check(r.returncode == 0, f"lockstep run failed: {r.stdout}{r.stderr}")
    viewer = subprocess.Popen([str(BIN / "viewer"), "--replay", str(run), "--http", "127.0.0.1:0",
                               "--duration", "60"], stdout=subprocess.PIPE, text=True)
    page = None
    try:
        line = viewer.stdout.readline()
        while line and "http://" not in line:
            line = viewer.stdout.readline()
        base = re.search(r"http://[\d.:]+/", line).group(0)
        page = Page(base + "?t=1", tmp, "page")  # opens the replay 1 s in
        report = wait_for_report(base, [1, 2, 3], 20, 30)
        check(report["error_count"] == 0, f"the page saw errors: {report['errors']}")
        check(report["rows"] == 3, f"the page has {report['rows']} node rows, not 3")
        page.screenshot(run / "view.png")
        bad = hostile_requests(base)
        before = status(base)["frames_pushed"]
        time.sleep(0.5)
        st = status(base)
        check(st["frames_pushed"] > before, "frames stopped after the bad requests")
        check(st["bad_requests"] >= bad, f"bad requests not counted: {st}")
        page.pump(0.5)
        check(not page.messages, f"the page logged: {page.messages}")
        page.stop()  # the browser closes
        time.sleep(0.5)
        st = status(base)
        check(st["clients"] == 0 and st["pages"]["1"]["open"] is False, f"the closed page is still open: {st}")
        print(f"viewer_test replay: {report['frames']} frames drawn, updates {report['updates']}, "
              f"screenshot {(run / 'view.png').stat().st_size} B")
    finally:
        if page:
            page.stop()
        viewer.send_signal(signal.SIGTERM)
        viewer.wait(timeout=10)
    check(viewer.returncode == 0, f"viewer exited {viewer.returncode}")
    summary = json.loads((run / "viewer.summary.json").read_text())
    check(summary["mode"] == "replay" and summary["frames_pushed"] > 0, f"summary: {summary}")


def test_live(tmp):
    run = tmp / "run"
    launcher = subprocess.Popen([str(EXPERIMENT), "hovercraft_formation_3", "--duration", "10", "--view",
                                 "--view-port", "0", "--port-base", "auto", "--out", str(run)],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                start_new_session=True)
    page = None
    out = []
    try:
        base = None
        for line in launcher.stdout:
            out.append(line)
            m = re.search(r"watch it at (http://[\d.:]+/)", line)
            if m:
                base = m.group(1)
                break
        check(base, "the launcher printed no viewer URL: " + "".join(out))
        page = Page(base, tmp, "page")
        # The fleet starts 2 s after clock_master: every vehicle moving on the
        # page, with its node's status and camera frames.
        report = wait_for_report(base, [1, 2, 3], 20, 20)
        check(report["error_count"] == 0, f"the page saw errors: {report['errors']}")
        frame = json.loads(get(base + "frame.json")[1])
        for v in frame["vehicles"]:
            check("truth" in v and "measured" in v and "plan" in v and "status" in v,
                  f"vehicle {v['id']} lacks truth, camera pose, plan or status: {sorted(v)}")
        page.screenshot(run / "view.png")
        hostile_requests(base)
        page.pump(0.5)
        check(not page.messages, f"the page logged: {page.messages}")
        page.stop(signal.SIGKILL)  # the browser dies mid-run
        page = None
        rest, _ = launcher.communicate(timeout=120)
        out.append(rest)
    finally:
        if page:
            page.stop()
        kill(launcher)
    text = "".join(out)
    check(launcher.returncode == 0, f"the run failed:\n{text}")
    metrics = json.loads((run / "metrics.json").read_text())
    for name, n in metrics["nodes"].items():
        check(n["steps"] >= 70 and n["missed"] == 0, f"{name}: {n['steps']} steps, {n['missed']} missed")
    # Ten seconds in, the formation is still closing behind the leader: the
    # same run without a viewer ends with its edges at 1.1, 5.1 and 1.8 cm
    # (scripts/experiment hovercraft_formation_3 --duration 10).
    for name, e in metrics["formation_edges"].items():
        check(e["final_m"] <= 0.08, f"edge {name} at {e['final_m']:.3f} m with a viewer watching")
    summary = json.loads((run / "viewer.summary.json").read_text())
    check(summary["mode"] == "live" and summary["datagrams"]["rejected"] == 0, f"summary: {summary}")
    check(summary["taken"]["measurements"] > 0 and summary["taken"]["status"] > 0, f"summary: {summary}")
    print(f"viewer_test live: page updates {report['updates']}, viewer CPU {100 * summary['cpu_share']:.1f} % "
          f"of one core, {summary['datagrams']['accepted']} datagrams")


def main():
    if len(sys.argv) != 2 or sys.argv[1] not in ("replay", "live"):
        sys.stderr.write("usage: viewer_test.py replay|live\n")
        return 2
    if not os.path.exists(CHROMIUM):
        sys.stderr.write("viewer_test: chromium is missing: scripts/bootstrap installs it\n")
        return 1
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="viewer_test_"))
    try:
        {"replay": test_replay, "live": test_live}[sys.argv[1]](tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("viewer_test: OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
