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
Chromium's own log must hold no console message (the page writes none).
Everything runs on loopback; every process and browser started here is
stopped, and the temporary folder removed.
"""
import json
import os
import pathlib
import re
import shutil
import signal
import socket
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


def browser(url, tmp, name, extra=()):
    """Headless Chromium on url in its own session (killed as a group)."""
    log = open(tmp / f"{name}.log", "w")
    argv = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
            "--user-data-dir=" + str(tmp / f"{name}-profile"), "--enable-logging=stderr", "--v=0",
            "--window-size=1400,900", *extra, url]
    return subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, start_new_session=True), tmp / f"{name}.log"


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


def console_messages(log):
    return [l for l in log.read_text(errors="replace").splitlines() if "CONSOLE" in l]


def screenshot(url, out, tmp):
    """A screenshot of the page after it has drawn a while."""
    p, log = browser(url, tmp, "shot", ["--hide-scrollbars", "--timeout=3000", f"--screenshot={out}"])
    try:
        p.wait(timeout=60)
    finally:
        kill(p)
    check(out.exists() and out.stat().st_size > 10_000, f"no screenshot at {out}: see {log}")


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
        page, log = browser(base, tmp, "page")
        report = wait_for_report(base, [1, 2, 3], 20, 30)
        check(report["error_count"] == 0, f"the page saw errors: {report['errors']}")
        check(report["rows"] == 3, f"the page has {report['rows']} node rows, not 3")
        bad = hostile_requests(base)
        before = status(base)["frames_pushed"]
        time.sleep(0.5)
        st = status(base)
        check(st["frames_pushed"] > before, "frames stopped after the bad requests")
        check(st["bad_requests"] >= bad, f"bad requests not counted: {st}")
        kill(page)  # the browser closes
        time.sleep(0.5)
        st = status(base)
        check(st["clients"] == 0 and st["pages"]["1"]["open"] is False, f"the closed page is still open: {st}")
        check(not console_messages(log), f"console messages: {console_messages(log)}")
        screenshot(base, run / "view.png", tmp)
        print(f"viewer_test replay: {report['frames']} frames drawn, updates {report['updates']}, "
              f"screenshot {(run / 'view.png').stat().st_size} B")
    finally:
        if page:
            kill(page)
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
        page, log = browser(base, tmp, "page")
        # The fleet starts 2 s after clock_master: every vehicle moving on the
        # page, with its node's status and camera frames.
        report = wait_for_report(base, [1, 2, 3], 20, 20)
        check(report["error_count"] == 0, f"the page saw errors: {report['errors']}")
        frame = json.loads(get(base + "frame.json")[1])
        for v in frame["vehicles"]:
            check("truth" in v and "measured" in v and "plan" in v and "status" in v,
                  f"vehicle {v['id']} lacks truth, camera pose, plan or status: {sorted(v)}")
        hostile_requests(base)
        kill(page, signal.SIGKILL)  # the browser dies mid-run
        page = None
        screenshot(base, run / "view.png", tmp)
        check(not console_messages(log), f"console messages: {console_messages(log)}")
        rest, _ = launcher.communicate(timeout=120)
        out.append(rest)
    finally:
        if page:
            kill(page)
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
