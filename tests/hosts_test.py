#!/usr/bin/python3
"""A fleet across hosts: three network-namespace hosts made by scripts/hosts,
the thesis's split (the testbed, the clock and the leader's node on h1, one
follower's node on h2 and one on h3), one CTest:

  hosts_test.py   (root; skipped, exit 77, otherwise)

1. scripts/hosts refuses bad arguments, makes three hosts and their file.
2. hovercraft_formation_3 runs across them for 10 s: every node binds its own
   host's address, misses no deadline, and its formation is within the same
   bound as on loopback; the one-way StatePlan delay (send stamp to the
   kernel's arrival) and the sync error against the master are measured.
3. The same with the leader's node as the clock (clock: leader), and with
   h3's processes in a time namespace whose monotonic clock is an hour
   ahead: node 3 compensates it (its offset to global time is the master's
   minus an hour, within the same sync bound).
4. scripts/hosts down removes every namespace it made, also when the test
   fails.
"""
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
EXPERIMENT = ROOT / "scripts" / "experiment"
HOSTS = ROOT / "scripts" / "hosts"
NAME = f"drhct{os.getpid() % 100000}"
SUBNET = f"10.231.{20 + os.getpid() % 200}"
HOUR_US = 3600 * 1_000_000

# The thesis's three PCs: the testbed, the clock and vehicle 1 on h1.
PLACEMENT = ["clock_master.address=h1:9100", "plant_sim.address=h1:9101",
             "vision_emulator.address=h1:9102", "radio_bridge.address=h1:9103",
             "vision_emulator.nodes[0].address=h1:9110", "vision_emulator.nodes[1].address=h2:9111",
             "vision_emulator.nodes[2].address=h3:9112"]


def check(cond, what):
    if not cond:
        raise AssertionError(what)


def pct(values, q):
    v = sorted(values)
    return v[min(len(v) - 1, int(q * len(v)))] if v else None


def run_fleet(hosts_file, out, extra=()):
    argv = [str(EXPERIMENT), "hovercraft_formation_3", "--duration", "10", "--hosts", str(hosts_file),
            "--out", str(out), *extra]
    for kv in PLACEMENT:
        argv += ["--set", kv]
    r = subprocess.run(argv, capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, f"the run failed:\n{r.stdout}{r.stderr}")
    metrics = json.loads((out / "metrics.json").read_text())
    for v, k in ((1, 1), (2, 2), (3, 3)):
        text = (out / f"node_{v}.out").read_text()
        check(f"on {SUBNET}.{k}:911{v - 1}" in text, f"node {v} did not run on h{k}: {text[:200]}")
    for name, n in metrics["nodes"].items():
        check(n["steps"] >= 90 and n["missed"] == 0, f"{name}: {n['steps']} steps, {n['missed']} missed")
    # The same bound as on loopback ten seconds in (tests/viewer_test.py):
    # the formation is still closing (1.1, 5.1, 1.8 cm on loopback here).
    for name, e in metrics["formation_edges"].items():
        check(e["final_m"] <= 0.08, f"edge {name} at {e['final_m']:.3f} m across hosts")
    return metrics


def node_sync_errors(out, master_offset_us, node_clock_offset_us):
    """|clock offset − truth| (µs) at every StatePlan each node received, with
    truth the master's global − monotonic minus the node's clock offset."""
    errors = {}
    for v, extra in node_clock_offset_us.items():
        lines = (out / f"node_{v}_rx.csv").read_text().splitlines()[1:]
        errors[v] = [abs(int(l.split(",")[3]) - (master_offset_us - extra)) for l in lines]
    return errors


def main():
    if os.geteuid() != 0:
        print("hosts_test: skipped: network namespaces need root")
        return 77
    for tool in ("ip", "unshare"):
        check(shutil.which(tool), f"{tool} is missing")
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="hosts_test_"))
    try:
        r = subprocess.run([str(HOSTS), "up", "0"], capture_output=True, text=True)
        check(r.returncode == 2 and "'0'" in r.stderr, f"up 0: {r.returncode} {r.stderr}")
        r = subprocess.run([str(HOSTS), "up", "3", "--subnet", "10.1"], capture_output=True, text=True)
        check(r.returncode == 2 and "--subnet" in r.stderr, f"a bad subnet: {r.returncode} {r.stderr}")
        hosts_file = tmp / "hosts.yaml"
        subprocess.run([str(HOSTS), "up", "3", "--name", NAME, "--subnet", SUBNET, "--out", str(hosts_file)],
                       check=True)
        r = subprocess.run([str(HOSTS), "up", "3", "--name", NAME, "--subnet", SUBNET, "--out",
                            str(tmp / "again.yaml")], capture_output=True, text=True)
        check(r.returncode == 1 and "exist already" in r.stderr, f"a second up: {r.stderr}")

        m = run_fleet(hosts_file, tmp / "run")
        check(m["sync_error_us"]["p99"] is not None, "no sync error measured on same-clock hosts")
        print(f"hosts_test: three hosts: comm delay p50 {m['comm_delay_us']['p50']:.0f} µs "
              f"p99 {m['comm_delay_us']['p99']:.0f} µs, by link {m['comm_delay_by_link_us']}; "
              f"sync error p50 {m['sync_error_us']['p50']:.0f} µs p99 {m['sync_error_us']['p99']:.0f} µs; "
              f"plan age at use p50 {m['plan_age_at_use_ms']['p50']:.1f} ms")
        # Loose bounds for a loaded 2-core machine; the goals (200 µs, 50 µs)
        # are reported in docs/hosts.md.
        check(m["comm_delay_us"]["p99"] <= 2000, f"comm delay p99 {m['comm_delay_us']['p99']} µs")
        check(m["sync_error_us"]["p99"] <= 200, f"sync error p99 {m['sync_error_us']['p99']} µs")

        # The compact form's placement keys: the testbed on h1, vehicle 2's
        # node on h2, vehicle 3's on h3.
        compact = tmp / "compact"
        r = subprocess.run([str(EXPERIMENT), "wheeled_formation_3", "--duration", "3", "--hosts",
                            str(hosts_file), "--out", str(compact), "--set", "host=h1",
                            "--set", "vehicles[1].host=h2", "--set", "vehicles[2].host=h3"],
                           capture_output=True, text=True, timeout=120)
        check(r.returncode == 0, f"the compact run failed:\n{r.stdout}{r.stderr}")
        for v in (1, 2, 3):
            text = (compact / f"node_{v}.out").read_text()
            check(f"on {SUBNET}.{v}:" in text, f"compact: node {v} did not run on h{v}: {text[:200]}")

        # The leader's node as the clock (Fig.103), across the hosts.
        m = run_fleet(hosts_file, tmp / "leader", ["--set", "clock=leader"])
        check(not (tmp / "leader" / "clock_master.out").exists(), "clock_master ran with clock: leader")
        check(m["sync_error_us"]["p99"] is not None and m["sync_error_us"]["p99"] <= 200,
              f"sync error against the leader's clock: {m['sync_error_us']}")
        print(f"hosts_test: clock: leader across hosts: sync error p50 {m['sync_error_us']['p50']:.0f} µs "
              f"p99 {m['sync_error_us']['p99']:.0f} µs")

        # h3 an hour ahead: its processes in a time namespace.
        text = hosts_file.read_text().replace(
            f'"ip netns exec {NAME}-h3"', f'"ip netns exec {NAME}-h3 unshare --time --monotonic 3600 --"')
        text = text.replace(f'exec {NAME}-h3 unshare --time --monotonic 3600 --", same_clock: true',
                            f'exec {NAME}-h3 unshare --time --monotonic 3600 --", same_clock: false')
        offset_file = tmp / "hosts_offset.yaml"
        offset_file.write_text(text)
        run = tmp / "offset"
        run_fleet(offset_file, run)
        master = json.loads((run / "clock_master.summary.json").read_text())["global_minus_monotonic_us"]
        # The followers log their clock offset at every plan they receive (the
        # leader has no neighbours).
        errors = node_sync_errors(run, master, {2: 0, 3: HOUR_US})
        for v, e in errors.items():
            check(e and pct(e, 0.99) <= 200, f"node {v}: sync error p99 {pct(e, 0.99)} µs with h3 an hour ahead")
        print("hosts_test: h3 an hour ahead: sync error p99 by node " +
              ", ".join(f"{v}: {pct(e, 0.99)} µs" for v, e in errors.items()))
    finally:
        subprocess.run([str(HOSTS), "down", "--name", NAME])
        shutil.rmtree(tmp, ignore_errors=True)
    left = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    check(NAME not in left, f"namespaces left behind: {left}")
    print("hosts_test: OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
