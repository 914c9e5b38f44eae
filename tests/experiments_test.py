#!/usr/bin/python3
"""Experiment tests through the launcher (scripts/experiment), one CTest each:

  experiments_test.py scenario NAME   NAME runs in lockstep; its metrics meet
                                      the bounds below (the thesis's claims)
  experiments_test.py determinism     two lockstep runs with one seed give
                                      identical metrics.json; another seed not
  experiments_test.py modes           the other actuation and prediction
                                      modes run in lockstep within bounds
  experiments_test.py backends        the thesis's scenarios with every vehicle
                                      on the dense backend meet the same bounds
  experiments_test.py scale           scripts/scale_scenario.py's chains run
                                      (every node steps) and a bad N is refused
  experiments_test.py processes       a shortened real-process run of
                                      hovercraft_obstacle_line writes every
                                      plot and a complete metrics.json
  experiments_test.py centralized     wheeled_formation_3 centralized and
                                      decentralized in lockstep both meet its
                                      bounds, with a closed-loop cost each; a
                                      short centralized process run steps
                                      every vehicle from one process
  experiments_test.py neighbourhood   fleet.mode neighbourhood (the first
                                      approach): the angle example and the
                                      triangle hold, ε (25) and (27) are
                                      reported, plans carry inputs; a short
                                      process run measures ε too
  experiments_test.py leader_clock    a process run with clock: leader: no
                                      clock_master, the leader's node serves
                                      time, every node syncs to it and steps
  experiments_test.py signed          a signed real-process run (key_file)
                                      syncs and steps: the launcher gives
                                      clock_master the key
  experiments_test.py lattice         the default lattice of 12 (displacement
                                      edges to the row ahead, a ramped start)
                                      holds in lockstep: <= 1 cm mean, <= 2 cm
                                      worst edge, no miss or fallback, no two
                                      vehicles within the 5 cm safety
                                      distance; with separation in fleet order it
                                      still holds and only vehicles listed
                                      earlier send plans for separation
  experiments_test.py obstacle_ring   starts of scripts/obstacle_ring (the
                                      saddle line facing the obstacle among
                                      them) reach (91)'s held point and (92)
                                      with the path cost; (87) as written
                                      stays behind the obstacle at start 0

Each run goes to a temporary folder that is removed afterwards; the process
run uses loopback ports of its own (from its pid) and the launcher stops
everything it started.
"""
import csv
import json
import math
import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import yaml

ROOT = pathlib.Path(__file__).resolve().parent.parent
EXPERIMENT = ROOT / "scripts" / "experiment"
# The executables: build/bin, or DRHC_BIN (CTest points it at its build).
BIN = pathlib.Path(os.environ.get("DRHC_BIN", ROOT / "build" / "bin"))
SCENARIOS = ROOT / "scripts" / "scenarios"

# Per scenario: (metric path, "<=" or ">", bound). "formation_edges.*.final_m"
# applies to every edge. Every scenario also needs exit code 0, no deadline
# misses and no solver failures.
FORMATION = [("formation_edges.*.final_m", "<=", 0.02)]
HOVERCRAFT = [("min_obstacle_clearance_m", ">", 0.0)]
# No two vehicles closer than the safety distance (centre to centre), where the
# scenario keeps it today; the wheeled formations that do not are listed in
# docs/limits.md.
SEPARATED = [("min_separation_m", ">", 0.05)]
BOUNDS = {
    # Section 2.5: both angles within 0.01 rad of π/2 from 5 s on.
    "angle_regulation": [("angle_error_max_after_5s_rad", "<=", 0.01)],
    # (59)/(60), simulated as Fig.83: steady tracking ≤ 3 cm.
    "wheeled_circle": [("tracking_rms_steady_m", "<=", 0.03)],
    # Through the camera and radio, with the offset-free estimate.
    "wheeled_circle_exp1": [("tracking_rms_steady_m", "<=", 0.03)],
    "wheeled_circle_exp2": [("tracking_rms_steady_m", "<=", 0.03)],
    "testbed_wheeled": [("tracking_rms_steady_m", "<=", 0.03)],
    "wheeled_line_untuned": [("tracking_rms_steady_m", "<=", 0.03)],
    "wheeled_line_angle": [("tracking_rms_steady_m", "<=", 0.03)],
    "wheeled_line_tuned": [("tracking_rms_steady_m", "<=", 0.03)],
    "wheeled_formation_2": FORMATION,
    "wheeled_formation_3": FORMATION,
    # Mixed reality: the leader goes through the camera, the followers are
    # simulated.
    "wheeled_formation_3_mixed_a": FORMATION,
    "wheeled_formation_3_mixed_b": FORMATION,
    # All three through the camera (beyond the thesis).
    "wheeled_formation_3_camera": FORMATION,
    # Six (the front triangle's edges weighed 3).
    "wheeled_formation_6": FORMATION,
    # 20 s: the fleet reaches the line at about 15 s, and the triangle may
    # still be closing: only the clearance is asserted.
    "hovercraft_obstacle_line": HOVERCRAFT + SEPARATED,
    # Settled formations, with the hovercraft camera filter.
    "hovercraft_obstacle_circle": HOVERCRAFT + FORMATION + SEPARATED,
    "hovercraft_obstacle_circle_fast": HOVERCRAFT + FORMATION + SEPARATED,
    # Section 6.3, with a 3 cm bound on the mean over the edges.
    "hovercraft_formation_3": HOVERCRAFT + FORMATION + SEPARATED + [
        ("formation_error_final_m", "<=", 0.03)],
    # The leader on the model identified from its step tests.
    "hovercraft_formation_3_identified": HOVERCRAFT + FORMATION + SEPARATED + [
        ("formation_error_final_m", "<=", 0.03)],
    "compute_time": [("tracking_rms_steady_m", "<=", 0.05)],
    # Open-loop step tests: they only have to run (tests/sysid_test.cc checks
    # what is identified from them).
    "sysid_hovercraft": SEPARATED,
    "sysid_wheeled": SEPARATED,
    "sysid_motor": [],
    "sysid_fan": [],
}

REQUIRED = ["scenario", "mode", "duration_s", "vehicles", "steps", "tracking_rms_m",
            "tracking_rms_steady_m", "formation_error_rms_m", "formation_error_final_m",
            "formation_error_sum_final_m", "min_obstacle_clearance_m", "min_separation_m",
            "solve_ms.p50", "solve_ms.p99", "solve_ms.max", "deadline_misses", "solver_failures",
            "comm_delay_us.p50", "comm_delay_us.p99", "measurement_age_ms.p50",
            "measurement_age_ms.max", "sync_error_us.p50", "sync_error_us.p99", "packets.sent",
            "packets.received", "packets.rejected", "exit_codes"]
PLOTS = ["paths.png", "formation_error.png", "neighbour_distances.png", "solve_time.png",
         "comm_delay.png", "measurement_age.png", "sync_error.png"]


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def lookup(metrics, path):
    """Values at a dotted path; '*' matches every key at its level."""
    values = [metrics]
    for part in path.split("."):
        nxt = []
        for v in values:
            if not isinstance(v, dict):
                continue
            if part == "*":
                nxt += list(v.values())
            elif part in v:
                nxt.append(v[part])
        values = nxt
    return values


def run(args, out, timeout=600):
    r = subprocess.run([str(EXPERIMENT)] + args + ["--out", str(out)], capture_output=True,
                       text=True, timeout=timeout)
    print(r.stdout[-3000:])
    sys.stderr.write(r.stderr[-3000:])
    return r.returncode, json.loads((out / "metrics.json").read_text()) if (out / "metrics.json").exists() else None


def node_summary(run_dir, v):
    return json.loads((run_dir / f"node_{v}.summary.json").read_text())


def test_scenario(name, tmp):
    if name not in BOUNDS:
        fail(f"{name}: no bounds in tests/experiments_test.py for this scenario")
    runs = []
    for seed in MEDIAN_OF_SEEDS.get(name, (None,)):
        args = [name, "--lockstep"] + (["--seed", str(seed)] if seed else [])
        rc, m = run(args, tmp / f"{name}_{seed}")
        if rc != 0 or m is None:
            fail(f"{name}: launcher exited {rc}")
        if m["mode"] != "lockstep" or m["exit_codes"] != {"lockstep": 0}:
            fail(f"{name}: mode {m['mode']}, exit codes {m['exit_codes']}")
        runs.append(m)
    label = f"{name} (median of seeds {MEDIAN_OF_SEEDS[name]})" if name in MEDIAN_OF_SEEDS else name
    check_bounds(label, runs, BOUNDS[name])


def test_determinism(tmp):
    args = ["wheeled_formation_3_camera", "--lockstep", "--duration", "8"]
    _, a = run(args, tmp / "a")
    _, b = run(args, tmp / "b")
    _, c = run(args + ["--seed", "7"], tmp / "c")
    if (tmp / "a" / "metrics.json").read_text() != (tmp / "b" / "metrics.json").read_text():
        fail("two lockstep runs with the same seed differ")
    for f in ("plant.csv", "node_3.csv", "vision.csv", "radio.csv"):
        if (tmp / "a" / f).read_bytes() != (tmp / "b" / f).read_bytes():
            fail(f"two lockstep runs with the same seed wrote different {f}")
    if a == c:
        fail("--seed 7 gave the same metrics as seed 1: the seed does not reach the run")
    print("determinism: identical metrics.json and logs for one seed; another seed differs")
    # scripts/compare puts them side by side, and into a report.
    r = subprocess.run([str(ROOT / "scripts" / "compare"), str(tmp / "a"), str(tmp / "c"), "--keys",
                        "formation_error_final", "--report", str(tmp / "cmp.md")],
                       capture_output=True, text=True, timeout=60)
    report = (tmp / "cmp.md").read_text() if (tmp / "cmp.md").exists() else ""
    if r.returncode != 0 or "| formation_error_final_m |" not in report or "](a/paths.png)" not in report:
        fail(f"compare --report: rc {r.returncode}, {r.stderr}\n{report}")


# (scenario, rhc setting added, bounds): retarded actuation (17) and the
# constant-velocity and σ-shift (88) neighbour predictions. What each
# measures, with its command, is in docs/results.md ("The other actuation and
# prediction modes", "The σ compensation of (88) as written"); the numbers in
# the comments below are seeds 1, 2, 3 of the mean formation error.
# Each bound applies to the median over seeds 1-3: these runs are chaotic,
# and the BLAS that MUMPS links (reference BLAS or OpenBLAS, whichever the
# machine has) changes their rounding. With OpenBLAS, constant velocity at
# seed 1 opened the formation to 10 cm (seeds 2-5: 1.8-2.9 cm).
MODE_SEEDS = (1, 2, 3)
# Formations whose per-edge results move by a centimetre from seed to seed
# (and with the BLAS the solver links): their bounds hold for the median of
# seeds 1-3.
MEDIAN_OF_SEEDS = {name: (1, 2, 3) for name in (
    "wheeled_formation_2", "wheeled_formation_3", "wheeled_formation_3_camera",
    "wheeled_formation_3_mixed_a", "wheeled_formation_3_mixed_b", "wheeled_formation_6",
    "hovercraft_formation_3", "hovercraft_formation_3_identified")}
MODES = [
    ("wheeled_formation_3_camera", "fleet.rhc.actuation=retarded",
     [("formation_error_final_m", "<=", 0.06), ("tracking_rms_steady_m", "<=", 0.08)]),
    # Constant velocity runs a neighbour circling at 1 rad/s along its
    # tangent for the whole 1 s horizon (0.37 m off at t + T), and the
    # wheeled followers' K = 10 on the terminal term pulls towards that
    # point: 4.6, 8.0, 7.6 cm (shared plans: 1.28, 1.66, 1.33 cm).
    ("wheeled_formation_3_camera", "fleet.rhc.prediction=constant_velocity",
     [("formation_error_final_m", "<=", 0.10)]),
    # (88) as written: 1.39, 0.89, 1.05 cm for seeds 1-3 (the approximation it
    # replaced, σ before arrival and the window cut at t + T: 3.7-4.8 cm).
    ("wheeled_formation_3_camera", "fleet.rhc.prediction=sigma_shift",
     [("formation_error_final_m", "<=", 0.03)]),
    ("hovercraft_formation_3", "fleet.rhc.prediction=sigma_shift",
     HOVERCRAFT + [("formation_error_final_m", "<=", 0.05)]),
]


def check_on_time(name, m):
    if m["deadline_misses"] != 0 or m["solver_failures"] != 0:
        fail(f"{name}: {m['deadline_misses']} deadline misses, {m['solver_failures']} solver failures")


def check_bounds(name, runs, bounds):
    """Every run: no missed deadline, no solver failure; each bound holds for
    the median over the runs of that run's worst value of the metric (for
    one run: every value)."""
    for m in runs:
        check_on_time(name, m)
    for path, op, bound in bounds:
        worst = []
        for m in runs:
            values = lookup(m, path)
            if not values or any(v is None for v in values):
                fail(f"{name}: {path} missing or null: {values}")
            worst.append(max(values) if op == "<=" else min(values))
        median = sorted(worst)[len(worst) // 2]
        ok = median <= bound if op == "<=" else median > bound
        print(f"{name}: {path} per run {[round(w, 4) for w in worst]}, median {median:.4f} "
              f"({op} {bound}: {'ok' if ok else 'NO'})")
        if not ok:
            fail(f"{name}: median {path} = {median} is not {op} {bound}")


def test_modes(tmp):
    for k, (name, setting, bounds) in enumerate(MODES):
        runs = []
        for seed in MODE_SEEDS:
            rc, m = run([name, "--lockstep", "--seed", str(seed), "--set", setting],
                        tmp / f"mode_{k}_{seed}")
            if rc != 0 or m is None:
                fail(f"{name} with {setting}, seed {seed}: launcher exited {rc}")
            runs.append(m)
        check_bounds(f"{name} with {setting} (median of seeds {MODE_SEEDS})", runs, bounds)


# The thesis's scenarios, which name Ipopt (fleet.solver), with every vehicle
# on the dense backend, the default of a scenario that names none, against the
# same bounds as with Ipopt, one seed each.
# Every scenario with a controller (the sysid_* step tests play schedules).
DENSE = ["angle_regulation", "wheeled_circle", "wheeled_circle_exp1", "wheeled_circle_exp2",
         "testbed_wheeled", "wheeled_line_tuned", "wheeled_line_untuned", "wheeled_line_angle",
         "wheeled_formation_2", "wheeled_formation_3", "wheeled_formation_3_camera",
         "wheeled_formation_3_mixed_a", "wheeled_formation_3_mixed_b", "wheeled_formation_6",
         "hovercraft_obstacle_line", "hovercraft_obstacle_circle", "hovercraft_obstacle_circle_fast",
         "hovercraft_formation_3", "hovercraft_formation_3_identified", "compute_time"]


# The --set that puts a scenario naming Ipopt on the dense backend.
DENSE_SET = ["--set", "fleet.solver.backend=dense_lm"]


def test_backends(tmp):
    for name in DENSE:
        rc, m = run([name, "--lockstep"] + DENSE_SET, tmp / f"dense_{name}")
        if rc != 0 or m is None:
            fail(f"{name} on dense_lm: launcher exited {rc}")
        check_bounds(f"{name} on dense_lm", [m], BOUNDS[name])
    # scripts/backends tables both backends side by side (docs/rhc.md).
    r = subprocess.run([str(ROOT / "scripts" / "backends"), "wheeled_formation_2", "--out", str(tmp / "table")],
                       capture_output=True, text=True, timeout=120)
    row = [l for l in r.stdout.splitlines() if l.startswith("| wheeled_formation_2 |")]
    cells = row[0].split("|") if row else []
    if r.returncode != 0 or len(cells) != 10 or " / " not in cells[2] or cells[8].strip() != "0":
        fail(f"scripts/backends: rc {r.returncode}, row {row}, {r.stderr[-500:]}")
    print(f"scripts/backends: {row[0]}")
    # scripts/closest finds the closest pair metrics.json reports, with who and
    # when, for wheeled [x y ...] and hovercraft [u v r x y θ] states alike.
    for run_dir in (tmp / "table" / "wheeled_formation_2_dense_lm", tmp / "dense_hovercraft_formation_3"):
        m = json.loads((run_dir / "metrics.json").read_text())
        r = subprocess.run([str(ROOT / "scripts" / "closest"), str(run_dir)],
                           capture_output=True, text=True, timeout=60)
        found = re.search(r"vehicles \d+ and \d+, ([0-9.]+) cm apart at ([0-9.]+) s", r.stdout)
        if r.returncode != 0 or not found or abs(float(found.group(1)) - m["min_separation_m"] * 100) > 0.006:
            fail(f"scripts/closest {run_dir.name}: rc {r.returncode}, {r.stdout} {r.stderr}; "
                 f"metrics {m['min_separation_m']}")
        print(f"scripts/closest {run_dir.name}: {r.stdout.strip()}")


def test_processes(tmp):
    # On loopback ports of its own (the launcher finds free ones).
    scenario = SCENARIOS / "hovercraft_obstacle_line.yaml"
    rc, m = run([str(scenario), "--duration", "6", "--port-base", "auto"], tmp / "run", timeout=120)
    if rc != 0 or m is None:
        fail(f"process run exited {rc}")
    missing = [k for k in REQUIRED if not lookup(m, k)]
    if missing:
        fail(f"metrics.json lacks {missing}")
    # Everything that applies to a 3-vehicle process run with an obstacle is
    # measured (not null).
    nulls = [k for k in REQUIRED if any(v is None for v in lookup(m, k))]
    if nulls:
        fail(f"metrics.json has null for {nulls}")
    if m["mode"] != "processes" or m["vehicles"] != 3 or m["packets"]["received"] == 0:
        fail(f"unexpected metrics: {m}")
    if set(m["exit_codes"]) != {"clock_master", "plant_sim", "vision_emulator", "radio_bridge",
                                "node_1", "node_2", "node_3"} or any(m["exit_codes"].values()):
        fail(f"exit codes {m['exit_codes']}")
    for p in PLOTS:
        f = tmp / "run" / p
        if not f.exists() or f.stat().st_size < 5000:
            fail(f"plot {p} missing or empty")
    report = (tmp / "run" / "report.md").read_text()
    for p in PLOTS:
        if f"]({p})" not in report:
            fail(f"report.md does not embed {p}")
    if "scripts/experiment" not in report:
        fail("report.md lacks the command that re-runs it")
    print(f"processes: metrics.json complete, {len(PLOTS)} plots, report.md embeds them")


def test_signed(tmp):
    # A signed scenario through the launcher: every process, clock_master
    # included, gets the key, so the node syncs and steps (before, the master
    # ran unsigned and the nodes never synced).
    text = (SCENARIOS / "wheeled_circle.yaml").read_text()
    key = tmp / "run.key"
    key.write_text(os.urandom(32).hex() + "\n")
    key.chmod(0o600)
    scenario = tmp / "wheeled_circle_signed.yaml"
    scenario.write_text(f"key_file: {key}\n" + text)
    rc, m = run([str(scenario), "--duration", "4", "--port-base", "auto"], tmp / "run", timeout=120)
    if rc != 0 or m is None:
        fail(f"signed process run exited {rc}")
    if any(m["exit_codes"].values()):
        fail(f"exit codes {m['exit_codes']}")
    if not m["steps"] or m["steps"] < 30:
        fail(f"the signed node stepped {m['steps']} times in 4 s")
    master = json.loads((tmp / "run" / "clock_master.summary.json").read_text())
    print(f"signed: {m['steps']} node steps, clock_master summary {master}")


def test_leader_clock(tmp):
    # clock: leader (Fig.103): no clock_master; the leader's node serves
    # global time and solves; everyone syncs to it and the fleet steps.
    rc, m = run(["hovercraft_formation_3", "--duration", "8", "--port-base", "auto",
                 "--set", "clock=leader"], tmp / "run", timeout=120)
    if rc != 0 or m is None:
        fail(f"leader-clock run exited {rc}")
    if "clock_master" in m["exit_codes"] or any(m["exit_codes"].values()):
        fail(f"exit codes {m['exit_codes']} (no clock_master expected)")
    if "serving global time" not in (tmp / "run" / "node_1.out").read_text():
        fail("node 1 did not serve global time")
    for name, n in m["nodes"].items():
        if n["steps"] < 70 or n["missed"]:
            fail(f"{name}: {n['steps']} steps, {n['missed']} missed")
    summary = json.loads((tmp / "run" / "node_1.summary.json").read_text())
    source = summary["time_source"]
    # Every arrival carried the kernel's stamp (docs/hosts.md).
    if summary["rx_kernel_stamps"] is not True or summary["rx_unstamped"] != 0:
        fail(f"receive stamps: kernel {summary['rx_kernel_stamps']}, unstamped {summary['rx_unstamped']}")
    if m["sync_error_us"]["p99"] is None or m["sync_error_us"]["p99"] > 200:
        fail(f"sync error against the leader's clock: {m['sync_error_us']}")
    print(f"leader clock: {source['requests_answered']} requests answered, sync error "
          f"{m['sync_error_us']}, comm delay {m['comm_delay_us']}")


def csv_rows(path):
    import csv
    return list(csv.DictReader(open(path)))


def radio_neutral_after_last_command(run_dir):
    """(last valid command, first neutral frame after it), global s, of a run
    whose commands stopped for good: the radio is neutral within T_cmd (0.25
    s) + one 20 ms frame of it and stays neutral to the end."""
    commands = csv_rows(run_dir / "radio_commands.csv")
    last_valid = max(int(r["t_us"]) for r in commands if r["valid"] == "1") * 1e-6
    frames = [r for r in csv_rows(run_dir / "radio.csv") if int(r["t_us"]) * 1e-6 > last_valid]
    neutral_at = next(int(r["t_us"]) * 1e-6 for r in frames if r["neutral"] == "1")
    if neutral_at - last_valid > 0.25 + 0.02:
        fail(f"radio neutral {neutral_at - last_valid:.3f} s after its last valid command")
    if any(r["neutral"] != "1" for r in frames if int(r["t_us"]) * 1e-6 >= neutral_at):
        fail("the radio left neutral after its commands stopped")
    return last_valid, neutral_at


def test_faults(tmp):
    # The failsafes with the faults made for real by the launcher's schedule,
    # on thesis experiment 1 (one wheeled vehicle under the camera, driven
    # through the radio), on ports of its own.
    scenario = SCENARIOS / "wheeled_circle_exp1.yaml"
    # 1. The camera frozen 3-6 s, clock_master killed at 7 s, radio_bridge at 9 s.
    faults = ("faults=[{at_s: 3, stop: vision_emulator, for_s: 3}, {at_s: 7, kill: clock_master},"
              " {at_s: 9, kill: radio_bridge}]")
    run_dir = tmp / "outages"
    rc, m = run([str(scenario), "--duration", "11", "--port-base", "auto", "--set", faults],
                run_dir, timeout=120)
    if m is None:
        fail(f"outage run exited {rc} without metrics")
    codes = m["exit_codes"]
    if rc != 0 or codes["node_1"] != 0 or codes["plant_sim"] != 0 or codes["vision_emulator"] != 0:
        fail(f"outage run: launcher {rc}, exit codes {codes} (a scheduled kill is no failure, and "
             "a killed clock_master leaves every process on its holdover)")
    done = csv_rows(run_dir / "faults.csv")
    if [(f["action"], f["process"], f["result"]) for f in done] != [
            ("stop", "vision_emulator", "done"), ("continue", "vision_emulator", "done"),
            ("kill", "clock_master", "done"), ("kill", "radio_bridge", "done")]:
        fail(f"faults.csv: {done}")
    t_stop, t_cont = float(done[0]["t_s"]), float(done[1]["t_s"])
    t_master, t_radio = float(done[2]["t_s"]), float(done[3]["t_s"])
    node = csv_rows(run_dir / "node_1.csv")
    held = [r for r in node if r["status"] == "not_solved"]
    if not held:
        fail("the node never held neutral while the camera was frozen")
    first_held = float(held[0]["t_s"])
    last_capture = first_held - float(held[0]["measurement_age_ms"]) * 1e-3
    before = [r for r in node if float(r["t_s"]) < first_held][-1]
    # Neutral at the first step past the 0.5 s age limit, which comes within
    # a step of the last capture's age limit (that capture at most a frame
    # and the camera's 60 ms delay before the stop).
    if not (float(before["measurement_age_ms"]) <= 500 < float(held[0]["measurement_age_ms"])
            and first_held <= t_stop + 0.5 + 0.1 + 0.1):
        fail(f"camera stopped at {t_stop:.3f} s, last capture {last_capture:.3f} s, first neutral "
             f"step at {first_held:.3f} s (age {held[0]['measurement_age_ms']} ms, the step "
             f"before {before['measurement_age_ms']} ms; limit 500 ms)")
    if any(r["u0"] != "0" or r["u1"] != "0" or r["neutral"] != "1" for r in held):
        fail("a held step commanded something other than neutral")
    after = [float(r["t_s"]) for r in node if r["status"] != "not_solved" and float(r["t_s"]) > first_held]
    if not after or after[0] > t_cont + 0.3:
        fail(f"the node did not plan again after the camera came back at {t_cont:.2f} s")
    # A held step solves nothing (and predicts nothing); the solves around it
    # are reported.
    if any(r["iterations"] != "0" for r in held):
        fail("a held step ran the solver")
    worst_ms = max(float(r["solve_ms"]) for r in node if first_held - 0.6 <= float(r["t_s"]) <= after[0])
    # The master is dead: the node plans on (holdover) and the plant keeps
    # stepping to the end on its own clock.
    late_steps = [r for r in node if float(r["t_s"]) > t_master + 1.0 and r["status"] != "not_solved"]
    if len(late_steps) < 10:
        fail(f"{len(late_steps)} planned steps after clock_master died")
    plant = [r for r in csv_rows(run_dir / "plant.csv") if r["vehicle"] == "1"]
    if float(plant[-1]["t_us"]) * 1e-6 < 10.5:
        fail(f"the plant stopped at {float(plant[-1]['t_us']) * 1e-6:.2f} s")
    # The radio is dead: the receiver holds neutral 0.2 s after its last frame.
    on = [float(r["t_us"]) * 1e-6 for r in plant if r["failsafe"] == "1" and float(r["t_us"]) * 1e-6 > t_radio]
    if not on or on[0] > t_radio + 0.2 + 0.03:
        fail(f"radio killed at {t_radio:.3f} s, receiver failsafe at {on[:1]}")
    if any(r["u0"] != "0" or r["u1"] != "0" for r in plant if float(r["t_us"]) * 1e-6 >= on[0]):
        fail("the receiver failsafe is not neutral")
    print(f"faults 1: camera frozen at {t_stop:.2f} s: neutral at {first_held:.2f} s (last capture "
          f"{last_capture:.3f} s), planning again at {after[0]:.2f} s, worst step {worst_ms:.2f} ms; "
          f"{len(late_steps)} steps after clock_master's kill; receiver neutral "
          f"{(on[0] - t_radio) * 1e3:.0f} ms after radio_bridge's")

    # 2. clock_master restarted at 3 s (its time starts over): every process
    # loses sync for good; the radio goes neutral within T_cmd + 20 ms of its
    # last valid command, the plant runs on flagged, and they exit 3.
    run_dir = tmp / "restart"
    rc, m = run([str(scenario), "--duration", "6", "--port-base", "auto", "--set",
                 "faults=[{at_s: 3, restart: clock_master}]"], run_dir, timeout=120)
    if m is None:
        fail(f"restart run exited {rc} without metrics")
    codes = m["exit_codes"]
    if rc == 0 or any(codes[n] != 3 for n in ("node_1", "plant_sim", "vision_emulator", "radio_bridge")):
        fail(f"restart run: launcher {rc}, exit codes {codes} (each process that lost sync exits 3)")
    t_restart = float(csv_rows(run_dir / "faults.csv")[0]["t_s"])
    last_valid, neutral_at = radio_neutral_after_last_command(run_dir)
    plant = csv_rows(run_dir / "plant.csv")
    flagged = [int(r["t_us"]) * 1e-6 for r in plant if r["synced"] == "0"]
    if not flagged or flagged[0] > t_restart + 1.0 or float(plant[-1]["t_us"]) * 1e-6 < 5.5:
        fail(f"plant: first holdover row at {flagged[:1]}, last row at {plant[-1]['t_us']} µs")
    summary = json.loads((run_dir / "node_1.summary.json").read_text())
    if not summary["sync"]["master_stepped"]:
        fail(f"node_1's summary: {summary['sync']}")
    print(f"faults 2: clock_master restarted at {t_restart:.2f} s: last valid command "
          f"{last_valid:.3f} s, radio neutral {1e3 * (neutral_at - last_valid):.0f} ms later, plant "
          f"on holdover from {flagged[0]:.2f} s; {summary['sync']['last_loss']}")

    # 3. clock_master's time steps (it keeps running): by 1 ms at 2 s, under
    # the 2 ms a correction may be, absorbed; by 0.5 s at 4 s, lost for good
    # in every process, as a restart: the radio neutral within T_cmd + 20 ms
    # of its last valid command, every process exits 3.
    run_dir = tmp / "step"
    rc, m = run([str(scenario), "--duration", "6", "--port-base", "auto", "--set",
                 "faults=[{at_s: 2, step_clock: clock_master, by_s: 0.001},"
                 " {at_s: 4, step_clock: clock_master, by_s: 0.5}]"], run_dir, timeout=120)
    if m is None:
        fail(f"clock-step run exited {rc} without metrics")
    codes = m["exit_codes"]
    processes = ("node_1", "plant_sim", "vision_emulator", "radio_bridge")
    if rc == 0 or any(codes[n] != 3 for n in processes) or codes["clock_master"] != 0:
        fail(f"clock-step run: launcher {rc}, exit codes {codes}")
    done = csv_rows(run_dir / "faults.csv")
    if [(f["action"], f["result"]) for f in done] != [
            ("step_clock", "stepped by +0.001000 s"), ("step_clock", "stepped by +0.500000 s")]:
        fail(f"faults.csv: {done}")
    t_big = float(done[1]["t_s"])
    for n in processes:
        sync = json.loads((run_dir / f"{n}.summary.json").read_text())["sync"]
        step = re.search(r"stepped by (-?[0-9.e+-]+) s", sync.get("last_loss", ""))
        if sync["losses"] != 1 or not sync["master_stepped"] or not step or \
                abs(float(step.group(1)) - 0.5) > 0.01:
            fail(f"{n}: one loss, for the 0.5 s step, expected: {sync}")
    last_valid, neutral_at = radio_neutral_after_last_command(run_dir)
    if last_valid < t_big - 0.3:
        fail(f"the radio's last valid command at {last_valid:.3f} s, before the 0.5 s step at "
             f"{t_big:.3f} s: the 1 ms step was not absorbed")
    print(f"faults 3: clock_master stepped by 1 ms at {float(done[0]['t_s']):.2f} s (absorbed) and "
          f"by 0.5 s at {t_big:.2f} s: last valid command {last_valid:.3f} s, radio neutral "
          f"{1e3 * (neutral_at - last_valid):.0f} ms later, every process exited 3")


def test_orphans(tmp):
    # SIGKILL to the launcher mid-run: its children get their parent-death
    # signal and none outlives it.
    out = tmp / "run"
    launcher = subprocess.Popen([str(EXPERIMENT), "wheeled_circle", "--duration", "30", "--port-base",
                                 "auto", "--out", str(out)], stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
    pids_file = out / "pids.yaml"
    deadline = time.time() + 20
    while not pids_file.exists() and time.time() < deadline:
        time.sleep(0.1)
    if not pids_file.exists():
        launcher.kill()
        fail("the launcher wrote no pids.yaml in 20 s")
    time.sleep(1.0)
    pids = yaml.safe_load(pids_file.read_text())
    launcher.kill()
    launcher.wait()

    def alive(pid):
        try:
            with open(f"/proc/{pid}/stat") as f:
                return f.read().split(") ")[-1].split()[0] != "Z"  # a zombie has exited
        except FileNotFoundError:
            return False

    deadline = time.time() + 5
    while any(alive(p) for p in pids.values()) and time.time() < deadline:
        time.sleep(0.1)
    left = {n: p for n, p in pids.items() if alive(p)}
    for p in left.values():
        os.kill(p, signal.SIGKILL)
    if left:
        fail(f"processes outlived the killed launcher: {left}")
    print(f"orphans: all {len(pids)} processes ended after the launcher's SIGKILL")


LINK_FAULTS = "link_faults={all: {loss: 0.2, jitter_s: 0.03, duplicate: 0.01, corrupt: 0.001}}"


def neutral_rows(run_dir, after_us=1_000_000):
    """plant.csv rows after after_us (global µs) whose inputs are all zero
    (neutral: the plant's T_cmd ran out), as (t_us, vehicle)."""
    rows = []
    with open(run_dir / "plant.csv") as f:
        for r in csv.DictReader(f):
            if int(r["t_us"]) > after_us and abs(float(r["u0"])) < 1e-5 and abs(float(r["u1"])) < 1e-5:
                rows.append((int(r["t_us"]), r["vehicle"]))
    return rows


def clean_and_faulted(tmp, label, extra):
    """wheeled_formation_3 in lockstep at seeds 1-3, clean and under
    LINK_FAULTS, with the --set options extra: each run's formation error (m),
    as (clean, faulted); the runs are in tmp / f"{label}_{clean|faults}_{seed}"."""
    clean, faulty = [], []
    for seed in (1, 2, 3):
        for runs, faults, name in ((clean, [], "clean"), (faulty, ["--set", LINK_FAULTS], "faults")):
            rc, m = run(["wheeled_formation_3", "--lockstep", "--seed", str(seed)] + extra + faults,
                        tmp / f"{label}_{name}_{seed}")
            if rc != 0 or m is None or m["exit_codes"] != {"lockstep": 0}:
                fail(f"{label} {name} lockstep run at seed {seed} exited {rc}")
            runs.append(m["formation_error_final_m"])
    return clean, faulty


def test_link_faults(tmp):
    # The link faults on every link: 20 % loss, 0-30 ms jitter, 1 %
    # duplicates, 0.1 % corrupted, on wheeled_formation_3 (three simulated
    # wheeled vehicles): in lockstep at seeds 1-3 against the clean runs, and
    # once as processes. Nothing crashes, every step runs, the layer's counts
    # match its rates, and the formation holds (median of seeds ≤ 3 cm on
    # Ipopt, ≤ 0.3 cm on dense_lm with repeats, ≤ 1.5 times the clean run's
    # with a 20 ms command lead as well).
    median = lambda v: sorted(v)[1]  # noqa: E731
    clean, faulty = clean_and_faulted(tmp, "ipopt", [])
    for seed in (1, 2, 3):
        counts = json.loads((tmp / f"ipopt_faults_{seed}" / "link_faults.summary.json").read_text())
        share = counts["lost"] / counts["datagrams"]
        if not 0.18 < share < 0.22 or counts["duplicated"] == 0 or counts["corrupted"] == 0:
            fail(f"seed {seed}: link fault counts {counts}")
        if not (tmp / f"ipopt_faults_{seed}" / "link.csv").exists():
            fail("lockstep wrote no link.csv")
    print(f"link faults, lockstep: formation error clean {[round(100 * e, 2) for e in clean]} cm, "
          f"with faults {[round(100 * e, 2) for e in faulty]} cm; medians {100 * median(clean):.2f} "
          f"and {100 * median(faulty):.2f} cm, ratio {median(faulty) / median(clean):.1f}")
    if median(faulty) > 0.03:
        fail(f"the formation did not hold under link faults: median {100 * median(faulty):.2f} cm")
    # The same on the dense backend with each step's sends repeated a quarter
    # period later (rhc.repeat_sends): a lost Command no longer puts a vehicle
    # to neutral at T_cmd, a lost plan comes before the neighbour's next step,
    # and the truths say which plan the plant played.
    clean, faulty = clean_and_faulted(
        tmp, "dense", DENSE_SET + ["--set", "rhc.repeat_sends=true"])
    for seed in (1, 2, 3):
        repeats = node_summary(tmp / f"dense_faults_{seed}", 2)["repeats_sent"]
        if repeats < 2 * 250:  # its Command and its plan to node 3, every step
            fail(f"seed {seed}: node 2 repeated {repeats} datagrams in 30 s")
    print(f"link faults, dense_lm, sends repeated: formation error clean "
          f"{[round(100 * e, 3) for e in clean]} cm, with faults {[round(100 * e, 3) for e in faulty]} "
          f"cm; ratio of medians {median(faulty) / median(clean):.1f}")
    # 0.3 cm: with the dense backend's cold starts the triangle settles with
    # its edge 3-2 at 0.56 cm (0.264 cm clean at every seed; 0.081 cm with one
    # cold start, whose first steps end in higher minima: docs/faults.md).
    if median(faulty) > 0.003:
        fail(f"dense, sends repeated: median {100 * median(faulty):.2f} cm under link faults")
    # And with each plan starting 20 ms after its step (rhc.command_lead_s):
    # a Command up to 20 ms late (less the solve) still starts on time, so
    # the Commands' jitter no longer costs; the issue's 1.5 times the clean run.
    clean, faulty = clean_and_faulted(
        tmp, "lead", DENSE_SET + ["--set", "rhc.repeat_sends=true",
                                                          "--set", "rhc.command_lead_s=0.02"])
    print(f"link faults, dense_lm, sends repeated, 20 ms lead: formation error clean "
          f"{[round(100 * e, 3) for e in clean]} cm, with faults {[round(100 * e, 3) for e in faulty]} "
          f"cm; ratio of medians {median(faulty) / median(clean):.2f}")
    if median(faulty) > 1.5 * median(clean) or median(clean) > 0.003:
        fail(f"dense, repeats, 20 ms lead: median {100 * median(faulty):.3f} cm under link faults "
             f"against {100 * median(clean):.3f} cm clean (the bound is 1.5 times, and 0.3 cm clean)")
    # And a Command the truths show never played sent again (rhc.resend_unplayed):
    # it fires only on a loss, and no vehicle goes to neutral (zero inputs)
    # after the start.
    lead_clean = clean
    clean, faulty = clean_and_faulted(
        tmp, "resend", DENSE_SET + ["--set", "rhc.repeat_sends=true",
                                                            "--set", "rhc.command_lead_s=0.02",
                                                            "--set", "rhc.resend_unplayed=true"])
    print(f"link faults, the same and Commands resent: formation error with faults "
          f"{[round(100 * e, 3) for e in faulty]} cm; ratio of medians {median(faulty) / median(clean):.2f}")
    if clean != lead_clean:
        fail(f"resend_unplayed changed the clean runs: {clean} against {lead_clean}")
    if median(faulty) > 1.5 * median(clean):
        fail(f"dense, repeats, lead, resends: median {100 * median(faulty):.3f} cm under link faults")
    for seed in (1, 2, 3):
        resent = sum(node_summary(tmp / f"resend_faults_{seed}", v)["commands_resent"] for v in (1, 2, 3))
        clean_resent = sum(node_summary(tmp / f"resend_clean_{seed}", v)["commands_resent"] for v in (1, 2, 3))
        if resent == 0 or clean_resent != 0:
            fail(f"seed {seed}: {resent} Commands resent under faults, {clean_resent} clean")
        if neutral := neutral_rows(tmp / f"resend_faults_{seed}"):
            fail(f"seed {seed}: neutral inputs with Commands resent, first at {neutral[0]}")
    # As processes: the fault layer on every process's sends; receivers reject
    # the corrupted (CRC or tag) and duplicated (replay) copies. The clock
    # link has the whole mix too: with 0-30 ms on the sync requests only,
    # every process syncs within a few seconds and keeps it (docs/faults.md).
    rc, m = run(["wheeled_formation_3", "--duration", "12", "--port-base", "auto", "--set",
                 LINK_FAULTS, "--set", "rhc.repeat_sends=true",
                 "--set", "rhc.command_lead_s=0.02"]
                + DENSE_SET, tmp / "processes", timeout=120)
    if rc != 0 or m is None or any(m["exit_codes"].values()):
        fail(f"process run with link faults: launcher {rc}, exit codes {m and m['exit_codes']}")
    sent = {"datagrams": 0, "lost": 0, "duplicated": 0, "corrupted": 0}
    rejected = {}
    for f in (tmp / "processes").glob("*.summary.json"):
        s = json.loads(f.read_text())
        for k in sent:
            sent[k] += s.get("link_faults", {}).get(k, 0)
        for reason, n in s.get("datagrams", {}).get("rejected_by", {}).items():
            rejected[reason] = rejected.get(reason, 0) + n
    share = sent["lost"] / max(1, sent["datagrams"])
    if not 0.17 < share < 0.23 or sent["duplicated"] == 0:
        fail(f"process run: fault layer counts {sent}")
    if rejected.get("replay", 0) == 0 or (sent["corrupted"] and not (rejected.get("bad_crc", 0) + rejected.get("bad_tag", 0))):
        fail(f"process run: receivers rejected {rejected} for {sent}")
    # Nodes step from when they have sync (about 2-3 s into the run here).
    if m["steps"] < 3 * 10 * 8:
        fail(f"process run: {m['steps']} node steps in 12 s")
    if m["sync_error_us"]["p99"] > 2000:
        fail(f"process run: sync error {m['sync_error_us']} µs over the 2 ms limit")
    repeats = sum(node_summary(tmp / "processes", v)["repeats_sent"] for v in (1, 2, 3))
    if repeats < 3 * 10 * 8:
        fail(f"process run: {repeats} datagrams repeated in 12 s")
    print(f"link faults, processes (dense_lm, sends repeated, 20 ms lead): {sent}, receivers rejected "
          f"{rejected}, formation error {100 * m['formation_error_final_m']:.2f} cm")


def udp_rcvbuf_errors():
    lines = [l.split() for l in open("/proc/net/snmp") if l.startswith("Udp:")]
    return int(lines[1][lines[0].index("RcvbufErrors")])


def test_flood(tmp):
    # 100 000 hostile datagrams (garbage, truncated, corrupted, unsigned,
    # forged, replayed, wrong-sender) at 10 kHz against a running signed
    # fleet (thesis experiment 1: camera, radio, one node): no process
    # crashes, every datagram is rejected and counted by its reason (the one
    # genuine Heartbeat per target aside), the radio drops every wrong-sender
    # Command, and the vehicle keeps being driven.
    out = tmp / "run"
    launcher = subprocess.Popen([str(EXPERIMENT), "wheeled_circle_exp1", "--duration", "16", "--port-base",
                                 "auto", "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True)
    deadline = time.time() + 20
    while not (out / "pids.yaml").exists() and time.time() < deadline:
        time.sleep(0.1)
    if not (out / "pids.yaml").exists():
        launcher.kill()
        fail("the fleet did not start")
    time.sleep(3.0)  # synced and stepping
    facts = yaml.safe_load((out / "facts.yaml").read_text())
    procs = {n: p["address"] for n, p in facts["processes"].items()}
    for v in facts["vehicles"]:
        if "role" in v:
            procs[f"node_{v['id']}"] = v["node_address"]
    rcv0 = udp_rcvbuf_errors()
    flood = subprocess.run([str(BIN / "wire_flood"), "--to", ",".join(procs.values()), "--radio",
                            procs["radio_bridge"], "--key", str(out / "run.key"), "--count", "100000",
                            "--rate", "10000"], capture_output=True, text=True, timeout=60)
    drops = udp_rcvbuf_errors() - rcv0
    stdout, _ = launcher.communicate(timeout=60)
    if flood.returncode != 0:
        fail(f"wire_flood exited {flood.returncode}: {flood.stderr}")
    sent = {l.split()[1]: int(l.split()[2]) for l in flood.stdout.splitlines() if l.startswith("wire_flood:")}
    codes = yaml.safe_load((out / "exit_codes.yaml").read_text())
    if launcher.returncode != 0 or any(codes.values()):
        fail(f"under the flood: launcher {launcher.returncode}, exit codes {codes}\n{stdout[-2000:]}")
    if sent["total"] < 100000:
        fail(f"wire_flood sent {sent}")
    # Per target: everything but the wrong-sender Commands (the radio's) and
    # the one genuine Heartbeat goes to the targets round-robin.
    per_target = (sent["total"] - sent["wrong_sender"]) / len(procs)
    reasons_seen = {}
    for name in procs:
        if name == "clock_master":
            continue  # it keeps no decode counts in a summary
        s = json.loads((out / f"{name}.summary.json").read_text())
        rejected = s["datagrams"]["rejected"]
        for r, n in s["datagrams"]["rejected_by"].items():
            reasons_seen[r] = reasons_seen.get(r, 0) + n
        if rejected < per_target - 1 - drops - 10:
            fail(f"{name} rejected {rejected} of about {per_target:.0f} hostile datagrams "
                 f"({s['datagrams']}, kernel drops {drops})")
    radio = json.loads((out / "radio_bridge.summary.json").read_text())
    if radio["commands_wrong_sender"] < sent["wrong_sender"] - drops:
        fail(f"radio: {radio['commands_wrong_sender']} wrong-sender commands dropped of {sent['wrong_sender']}")
    for r in ("bad_crc", "missing_tag", "bad_tag", "replay"):
        if not reasons_seen.get(r):
            fail(f"no datagram rejected as {r}: {reasons_seen}")
    node = csv_rows(out / "node_1.csv")
    if len(node) < 130:
        fail(f"the node stepped {len(node)} times in 16 s under the flood")
    print(f"flood: {sent['total']} hostile datagrams ({sent}); rejected by reason {reasons_seen}; "
          f"radio dropped {radio['commands_wrong_sender']} wrong-sender commands; kernel drops {drops}; "
          f"every exit code 0; node steps {len(node)}")


def test_scale(tmp):
    gen = ROOT / "scripts" / "scale_scenario.py"
    for bad in ("0", "x", "81"):
        r = subprocess.run([str(gen), bad], capture_output=True, text=True, timeout=30)
        if r.returncode == 0 or "usage" not in r.stderr:
            fail(f"scale_scenario.py {bad}: exit {r.returncode}, stderr {r.stderr!r}")
    r = subprocess.run([str(gen), "5"], capture_output=True, text=True, timeout=30, check=True)
    scenario = tmp / "chain5.yaml"
    scenario.write_text(r.stdout)
    rc, m = run([str(scenario), "--lockstep", "--duration", "4"], tmp / "chain")
    if rc != 0 or m is None or m["vehicles"] != 5:
        fail(f"chain of 5: launcher exited {rc}, metrics {m and m['vehicles']}")
    check_on_time("chain of 5", m)
    # Node i steps from (i - 1)·δ on (once it has its neighbour's first plan).
    for v in range(1, 6):
        rows = (tmp / "chain" / f"node_{v}.csv").read_text().splitlines()[1:]
        if len(rows) < 40 - 2 * v:
            fail(f"chain of 5: node {v} made {len(rows)} steps in 4 s")
    print(f"scale: a chain of 5 runs, {m['steps']} steps")


def test_centralized(tmp):
    costs = {}
    for mode in ("decentralized", "centralized"):
        rc, m = run(["wheeled_formation_3", "--lockstep", "--set", f"mode={mode}"], tmp / mode)
        if rc != 0 or m is None:
            fail(f"wheeled_formation_3 {mode}: launcher exited {rc}")
        if m["fleet_mode"] != mode:
            fail(f"wheeled_formation_3 {mode}: metrics say {m['fleet_mode']}")
        check_bounds(f"wheeled_formation_3 {mode}", [m], BOUNDS["wheeled_formation_3"])
        cost = m["closed_loop_cost"]
        if not cost or not cost["total"] > 0 or set(cost["by_vehicle"]) != {"1", "2", "3"}:
            fail(f"wheeled_formation_3 {mode}: closed_loop_cost {cost}")
        costs[mode] = cost["total"]
    # The second approach's StatePlans carry no inputs: 521 bytes each.
    sent = node_summary(tmp / "decentralized", 1)["plans_sent"]
    if sent["datagrams"] < 290 or sent["bytes"] != 521 * sent["datagrams"]:
        fail(f"wheeled_formation_3 decentralized: node 1 sent {sent}")
    # The centralized run shares no plans: it has no StatePlans to count.
    if m["packets"]["sent"] != 0:
        fail(f"centralized run sent {m['packets']['sent']} StatePlans")
    print(f"closed-loop cost DRHC {costs['decentralized']:.4f}, centralized {costs['centralized']:.4f}, "
          f"ratio {costs['decentralized'] / costs['centralized']:.3f}")
    # Real processes: one central process for the fleet, every vehicle steps.
    rc, m = run(["wheeled_formation_3", "--set", "mode=centralized", "--duration", "6",
                 "--port-base", "auto"], tmp / "processes", timeout=120)
    if rc != 0 or m is None:
        fail(f"centralized processes: launcher exited {rc}")
    if set(m["exit_codes"]) != {"clock_master", "plant_sim", "vision_emulator", "radio_bridge", "central"} \
            or any(m["exit_codes"].values()):
        fail(f"centralized processes: exit codes {m['exit_codes']}")
    for v in ("1", "2", "3"):
        if m["nodes"][f"node_{v}"]["steps"] < 50:
            fail(f"centralized processes: vehicle {v} made {m['nodes'][f'node_{v}']['steps']} steps in 6 s")
    check_on_time("centralized processes", m)
    # The controller restarted at 3 s: its logs go on after its first life's
    # (one header, every step of both lives, in time order), and it solves
    # its first joint problem ahead instead of stepping cold, so its first
    # step after the restart re-solves from that in a few iterations.
    run_dir = tmp / "restart"
    rc, m = run(["wheeled_formation_3", "--set", "mode=centralized", "--duration", "6",
                 "--port-base", "auto", "--set", "faults=[{at_s: 3, restart: central}]"],
                run_dir, timeout=120)
    if rc != 0 or m is None:
        fail(f"centralized restart: launcher exited {rc}")
    t_restart = float(csv_rows(run_dir / "faults.csv")[0]["t_s"])
    for v in ("1", "2", "3"):
        text = (run_dir / f"node_{v}.csv").read_text()
        if text.count("t_s,") != 1:
            fail(f"centralized restart: node_{v}.csv has {text.count('t_s,')} headers")
        rows = csv_rows(run_dir / f"node_{v}.csv")
        times = [float(r["t_s"]) for r in rows]
        before = [t for t in times if t < t_restart]
        after = [r for r in rows if float(r["t_s"]) > t_restart]
        if len(before) < 25 or len(after) < 20 or times != sorted(times):
            fail(f"centralized restart: node_{v}.csv has {len(before)} steps before the restart "
                 f"at {t_restart:.2f} s and {len(after)} after (in order: {times == sorted(times)})")
        first = after[0]
        if first["status"] not in ("success", "acceptable"):
            fail(f"centralized restart: vehicle {v}'s first step after it at {first['t_s']} s: "
                 f"{first['status']} in {first['iterations']} iterations")
    primes = [l for l in (run_dir / "central.out").read_text().splitlines() if "solved ahead" in l]
    if len(primes) != 2 or "step t = 0 s" not in primes[0]:
        fail(f"centralized restart: the controller's solves ahead: {primes}")
    print(f"centralized restart at {t_restart:.2f} s: {primes[1]}; first step after it at "
          f"{after[0]['t_s']} s, {after[0]['status']} in {after[0]['iterations']} iterations")
    # Down for a second (killed at 2.5 s, started at 3.5 s), so the vehicles
    # stood while the reference ran on: the leader rejoins the reference where
    # it stands (rhc.rejoin_ramp_s) instead of chasing the circle (76) at t.
    run_dir = tmp / "down_1s"
    rc, m = run(["wheeled_formation_3", "--set", "mode=centralized", "--duration", "6",
                 "--port-base", "auto", "--set",
                 "faults=[{at_s: 2.5, kill: central}, {at_s: 3.5, start: central}]"],
                run_dir, timeout=120)
    if rc != 0 or m is None:
        fail(f"centralized down 1 s: launcher exited {rc}")
    said = [l for l in (run_dir / "central.out").read_text().splitlines() if "rejoins" in l]
    t_start = float(csv_rows(run_dir / "faults.csv")[1]["t_s"])
    first = [r for r in csv_rows(run_dir / "node_1.csv") if float(r["t_s"]) > t_start][0]
    t = float(first["t_plan_s"])
    at, ref = (float(first["x"]), float(first["y"])), (float(first["ref_x"]), float(first["ref_y"]))
    circle = (1.6 + 0.75 * math.cos(t), 1.2 + 0.75 * math.sin(t))  # (76) at t: what a chase reads
    if len(said) != 1 or math.dist(at, ref) > 0.1 or math.dist(at, circle) < 0.3 \
            or first["status"] not in ("success", "acceptable"):
        fail(f"centralized down 1 s: {said}; leader at {at} at {t} s, reference {ref} "
             f"(the circle at t: {circle}), {first['status']}")
    print(f"centralized down 1 s: {said[0]}; the leader {math.dist(at, ref) * 100:.1f} cm from its "
          f"reference, {math.dist(at, circle) * 100:.0f} cm from the circle at t")


def test_neighbourhood(tmp):
    """fleet.mode neighbourhood, the first DRHC approach (24)-(27): the angle
    example and wheeled_formation_3 hold, each follower reports ε (25) and
    the check (27), and its StatePlans carry its inputs (921 bytes, not 521)."""
    out = tmp / "angle"
    rc, m = run(["angle_regulation", "--lockstep", "--set", "fleet.mode=neighbourhood"], out)
    if rc != 0 or m is None or m["fleet_mode"] != "neighbourhood":
        fail(f"angle_regulation neighbourhood: launcher exited {rc}, metrics {m and m['fleet_mode']}")
    check_bounds("angle_regulation neighbourhood", [m], BOUNDS["angle_regulation"])
    mm = node_summary(out, 2)["mismatch_25"]
    # H2's estimate of H1 matches H1's own plan once both settle.
    if not mm or mm["samples"] < 90 or not mm["epsilon"]["p50"] <= 1e-3:
        fail(f"angle_regulation neighbourhood: node 2 mismatch_25 {mm}")
    if node_summary(out, 1)["mismatch_25"] is not None:
        fail("angle_regulation neighbourhood: the leader estimates nobody, yet reports ε")
    # The literal approach on the triangle: it holds, but looser than the
    # second approach (docs/approaches.md); with the prior on the shared
    # plans within the formation bound.
    for label, extra, edge_bound in (("literal", [], 0.05),
                                     ("prior", ["--set", "fleet.rhc.neighbourhood_prior_weight=10"], 0.02)):
        out = tmp / f"triangle_{label}"
        rc, m = run(["wheeled_formation_3", "--lockstep", "--set", "mode=neighbourhood"] + extra, out)
        if rc != 0 or m is None:
            fail(f"wheeled_formation_3 neighbourhood {label}: launcher exited {rc}")
        check_bounds(f"wheeled_formation_3 neighbourhood {label}", [m],
                     [("formation_edges.*.final_m", "<=", edge_bound)])
        if not m["closed_loop_cost"] or not 0 < m["closed_loop_cost"]["total"] < 2.0:
            fail(f"wheeled_formation_3 neighbourhood {label}: closed_loop_cost {m['closed_loop_cost']}")
        for v, neighbours in ((2, 1), (3, 2)):
            s = node_summary(out, v)
            mm = s["mismatch_25"]
            if not mm or mm["samples"] < 290 * neighbours or mm["check_27_held_fraction"] < 0.9:
                fail(f"wheeled_formation_3 neighbourhood {label}: node {v} mismatch_25 {mm}")
        for v in (1, 2):  # the nodes whose plans others use
            sent = node_summary(out, v)["plans_sent"]
            if sent["datagrams"] < 290 or sent["bytes"] != 921 * sent["datagrams"]:
                fail(f"wheeled_formation_3 neighbourhood {label}: node {v} sent {sent}")
    # Real processes: the inputs cross the wire and ε is measured there too.
    out = tmp / "processes"
    rc, m = run(["wheeled_formation_3", "--set", "mode=neighbourhood", "--duration", "6",
                 "--port-base", "auto"], out, timeout=120)
    if rc != 0 or m is None or any(m["exit_codes"].values()):
        fail(f"neighbourhood processes: launcher exited {rc}, exit codes {m and m['exit_codes']}")
    check_on_time("neighbourhood processes", m)
    mm = node_summary(out, 3)["mismatch_25"]
    if not mm or mm["samples"] < 80:
        fail(f"neighbourhood processes: node 3 mismatch_25 {mm}")


def test_lattice(tmp):
    gen = ROOT / "scripts" / "lattice_scenario.py"
    scenario = tmp / "lattice12.yaml"
    scenario.write_text(subprocess.run([str(gen), "12", "--duration", "20"], capture_output=True,
                                       text=True, timeout=30, check=True).stdout)
    bounds = [("formation_error_final_m", "<=", 0.01),
              ("formation_edges.*.final_m", "<=", 0.02),
              ("min_separation_m", ">", 0.05),
              ("tracking_rms_steady_m", "<=", 0.01)]
    rc, m = run([str(scenario), "--lockstep"], tmp / "plain")
    if rc != 0 or m is None or m["vehicles"] != 12:
        fail(f"lattice of 12: launcher exited {rc}")
    check_bounds("lattice of 12", [m], bounds)
    # The separation term as it comes (mutual half-planes over the plan's
    # first 0.2 s) keeps clear of a lattice that holds: the same bounds.
    rc, m = run([str(scenario), "--lockstep", "--set", "rhc.separation_m=0.05"], tmp / "separated")
    if rc != 0 or m is None:
        fail(f"lattice of 12, separation: launcher exited {rc}")
    check_bounds("lattice of 12 with separation", [m], bounds)
    # Separation in fleet order: the formation still holds; the last vehicle,
    # which nobody keeps an edge to and which yields to all, sends no plan,
    # and the leader sends its plan to all eleven.
    rc, m = run([str(scenario), "--lockstep", "--set", "rhc.separation_m=0.05", "--set",
                 "rhc.separation_priority=fleet_order"], tmp / "ordered")
    if rc != 0 or m is None:
        fail(f"lattice of 12, separation in fleet order: launcher exited {rc}")
    for path, op, bound in bounds[:2]:
        worst = max(lookup(m, path))
        print(f"lattice of 12 ordered: {path} {worst:.4f} ({op} {bound})")
        if not worst <= bound:
            fail(f"lattice of 12, separation in fleet order: {path} = {worst} > {bound}")
    last = node_summary(tmp / "ordered", 12)["plans_sent"]["datagrams"]
    first = node_summary(tmp / "ordered", 1)["plans_sent"]["datagrams"]
    steps = m["nodes"]["node_1"]["steps"]
    if last != 0 or first != 11 * steps:
        fail(f"lattice of 12 ordered: node 12 sent {last} plans, node 1 {first} in {steps} steps")
    print(f"lattice: holds; in fleet order node 1 sent {first} plans, node 12 none")


def test_obstacle_ring(tmp):
    ring = ROOT / "scripts" / "obstacle_ring"
    r = subprocess.run([str(ring), "--only", "16"], capture_output=True, text=True, timeout=30)
    if r.returncode == 0 or "start 16" not in r.stderr:
        fail(f"obstacle_ring --only 16: exit {r.returncode}, stderr {r.stderr!r}")
    # Starts where (87) as written fails (0: on the saddle line, facing the
    # obstacle; 4 and 12 facing away from the path), and for (92) three of
    # the thirteen where it stays behind.
    for reference, starts in (("line91_hold", "0,4,12"), ("circle92", "0,2,8")):
        r = subprocess.run([str(ring), "--reference", reference, "--only", starts, "--check",
                            "--out", str(tmp / f"ring_{reference}")],
                           capture_output=True, text=True, timeout=600)
        print(r.stdout, end="")
        if r.returncode != 0:
            fail(f"obstacle_ring {reference} starts {starts}: {r.stderr.strip()}")
    r = subprocess.run([str(ring), "--literal", "--only", "0", "--out", str(tmp / "ring_literal")],
                       capture_output=True, text=True, timeout=300)
    print(r.stdout, end="")
    if r.returncode != 0 or "FAIL" not in r.stdout:
        fail(f"obstacle_ring --literal --only 0: expected start 0 to fail with (87) as written, "
             f"got exit {r.returncode}: {r.stdout!r}")


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="drhc_experiments_"))
    try:
        if sys.argv[1] == "scenario":
            test_scenario(sys.argv[2], tmp)
        elif sys.argv[1] == "determinism":
            test_determinism(tmp)
        elif sys.argv[1] == "modes":
            test_modes(tmp)
        elif sys.argv[1] == "backends":
            test_backends(tmp)
        elif sys.argv[1] == "processes":
            test_processes(tmp)
        elif sys.argv[1] == "scale":
            test_scale(tmp)
        elif sys.argv[1] == "flood":
            test_flood(tmp)
        elif sys.argv[1] == "link_faults":
            test_link_faults(tmp)
        elif sys.argv[1] == "orphans":
            test_orphans(tmp)
        elif sys.argv[1] == "faults":
            test_faults(tmp)
        elif sys.argv[1] == "leader_clock":
            test_leader_clock(tmp)
        elif sys.argv[1] == "signed":
            test_signed(tmp)
        elif sys.argv[1] == "centralized":
            test_centralized(tmp)
        elif sys.argv[1] == "lattice":
            test_lattice(tmp)
        elif sys.argv[1] == "obstacle_ring":
            test_obstacle_ring(tmp)
        elif sys.argv[1] == "neighbourhood":
            test_neighbourhood(tmp)
        else:
            print(__doc__)
            return 2
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
