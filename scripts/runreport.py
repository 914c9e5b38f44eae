"""Metrics, plots and report of a run folder, the same for both modes.

A run folder (written by scripts/experiment, as processes or --lockstep)
holds scenario.yaml (the scenario as run, in long form, logs pointing into
the folder), facts.yaml (what the C++ loader resolved: vehicles, roles,
edges, obstacles, addresses, seeds; `node --print-facts`), run.yaml (scenario
name, mode, duration, command), exit_codes.yaml, the plant log (ground
truth), the camera and radio logs, per vehicle node_ID.csv (one row per
step), node_ID_rx.csv (StatePlans received, with their one-way delay and the
node's clock offset) and node_ID.out, and every process's NAME.summary.json.
This module reads facts.yaml, the logs and the summaries: never the
scenario's own keys (their owner is the C++ loader) nor printed text.

write_report(run_dir) writes metrics.json, the PNG plots and report.md.
Every metric is in SI units (or the unit its name says) and null where it
does not apply. Ground truth is the plant log; t ≥ 0 is the experiment.
"""
import csv
import json
import math
import os
import pathlib
import subprocess

import numpy as np
import yaml

FINAL_WINDOW_S = 5.0  # formation_error_final_m: mean over the last 5 s
# Models whose plant state is no position in the plane: the angle-only
# vehicle (31), the rig motor and the bench fan (plotted against time).
NOT_IN_PLANE = ("angle", "motor", "fan")
# The executables: build/bin, or DRHC_BIN (as scripts/experiment).
BIN = pathlib.Path(os.environ.get("DRHC_BIN", pathlib.Path(__file__).resolve().parent.parent / "build" / "bin"))


def _pct(values, q):
    """The project's one percentile (common/util/percentile.h): the order
    statistic at index floor(q·n), clamped to n − 1; no interpolation."""
    v = np.sort(np.asarray(values, dtype=float))
    return float(v[min(len(v) - 1, int(q * len(v)))]) if len(v) else None


class Run:
    """The logs of one run folder, loaded once."""

    def __init__(self, run_dir):
        self.dir = pathlib.Path(run_dir)
        facts = self.dir / "facts.yaml"
        if not facts.exists():
            raise FileNotFoundError(f"{facts}: missing (scripts/experiment writes it with node --print-facts)")
        self.facts = yaml.safe_load(facts.read_text())
        info = self.dir / "run.yaml"
        self.info = yaml.safe_load(info.read_text()) if info.exists() else {}
        self.duration = float(self.info.get("duration_s", self.facts["duration_s"]))
        self.period = float(self.facts["period_s"])
        plant = self.facts["vehicles"]
        self.fleet = {int(v["id"]): v for v in plant if "role" in v}
        self.models = {int(v["id"]): v["model"] for v in plant}
        self.track_rows = {int(v["id"]): v["track_rows"] for v in plant}
        self.edges = [(i, int(n["id"]), float(n["r_ij"]))
                      for i, v in self.fleet.items() if v["role"] == "follower"
                      for n in v["neighbours"]]
        self.obstacles = [(np.array(o["center"], float), float(o["radius"]))
                          for o in self.facts["obstacles"]]
        self.plant_log = pathlib.Path(self.facts["processes"]["plant_sim"]["log"]).name
        self.truth = self._load_truth()
        self.nodes = {v: self._csv(f"node_{v}.csv") for v in self.fleet}
        self.rx = {v: self._csv(f"node_{v}_rx.csv") for v in self.fleet}
        self.summaries = {p.name[:-len(".summary.json")]: json.loads(p.read_text())
                          for p in self.dir.glob("*.summary.json")}

    def _csv(self, name):
        p = self.dir / name
        return list(csv.DictReader(open(p))) if p.exists() else []

    def _load_truth(self):
        """{vehicle: (t_s array, xy array)} from the plant log. An angle-only
        vehicle's "position" is (θ, 0): distances between two are |θ_i − θ_j|;
        a rig motor's is its wheel angle (φ, 0), a bench fan's its motor's
        average voltage (V̄, 0)."""
        cols = {v: (f"s{x}", f"s{y}" if y >= 0 else None) for v, (x, y) in self.track_rows.items()}
        rows = {v: [] for v in self.models}
        log = self.dir / self.plant_log
        if log.exists():
            for r in csv.DictReader(open(log)):
                v = int(r["vehicle"])
                if v in rows:
                    x, y = cols[v]
                    rows[v].append((int(r["t_us"]) * 1e-6, float(r[x]), float(r[y]) if y else 0.0))
        out = {}
        for v, rs in rows.items():
            a = np.array(rs, float).reshape(-1, 3)
            out[v] = (a[:, 0], a[:, 1:])
        return out

    def position_at(self, v, t):
        """The true position of v at times t (linear between plant samples)."""
        ts, xy = self.truth[v]
        return np.column_stack([np.interp(t, ts, xy[:, 0]), np.interp(t, ts, xy[:, 1])])

    def experiment_times(self):
        """The plant's sample times inside the experiment [0, duration]."""
        ts = next(iter(self.truth.values()))[0] if self.truth else np.array([])
        return ts[(ts >= 0) & (ts <= self.duration + 1e-9)]

    def plane_ids(self):
        """The vehicles in the plane: an angle-only vehicle's, a rig motor's or
        a bench fan's "position" is no place (see _load_truth)."""
        return sorted(v for v in self.truth if self.models[v] not in NOT_IN_PLANE)

    def pair_distances(self, t):
        """{(a, b): distance at each of the times t} for every pair a < b of
        vehicles in the plane, from ground truth."""
        ids = self.plane_ids()
        return {(a, b): np.linalg.norm(self.position_at(a, t) - self.position_at(b, t), axis=1)
                for k, a in enumerate(ids) for b in ids[k + 1:]}

    def edge_series(self):
        """{(i, j, r): (t, distance)} over the experiment, from ground truth."""
        t = self.experiment_times()
        return {(i, j, r): (t, np.linalg.norm(self.position_at(i, t) - self.position_at(j, t), axis=1))
                for i, j, r in self.edges if len(t)}


def _tracking(run, from_s):
    """RMS of the leaders' true position against the reference each logged,
    at the plan start t_plan_s, over steps from from_s; None without one."""
    sq = []
    for v, rows in run.nodes.items():
        if run.fleet[v]["role"] != "leader":
            continue  # an angle follower logs its neighbour's angle as its reference
        rows = [r for r in rows if r["ref_x"] != "" and float(r["t_plan_s"]) >= from_s]
        if not rows or len(run.truth.get(v, ([],))[0]) == 0:
            continue
        t = np.array([float(r["t_plan_s"]) for r in rows])
        angle = run.track_rows[v][1] < 0  # its "position" is (θ, 0)
        ref = np.array([[float(r["ref_x"]), 0.0 if angle else float(r["ref_y"])] for r in rows])
        sq.extend(np.sum((run.position_at(v, t) - ref) ** 2, axis=1))
    return math.sqrt(float(np.mean(sq))) if sq else None


def _closed_loop_cost(run):
    """Every vehicle's cost functional on the ground truth over the experiment
    (build/bin/closed_loop_cost, the solver's own cost terms; see
    common/app/closed_loop_cost.h): {total, beyond_thesis, by_vehicle,
    by_term}; None without the run's scenario.yaml or plant log."""
    scenario, plant = run.dir / "scenario.yaml", run.dir / run.plant_log
    if not scenario.exists() or not plant.exists():
        return None
    exe = BIN / "closed_loop_cost"
    if not exe.exists():
        raise FileNotFoundError(f"{exe}: missing: build first (scripts/bootstrap)")
    out = subprocess.run([str(exe), "--scenario", str(scenario), "--plant", str(plant),
                          "--from", "0", "--to", str(run.duration)],
                         capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(f"closed_loop_cost failed on {run.dir}: {out.stderr.strip()}")
    return json.loads(out.stdout)


def _master_offset(run):
    """The time source's global − monotonic offset (µs), from its summary:
    clock_master's, or with clock: leader the serving node's; None when there
    is none for the whole run."""
    if "clock_master" in run.summaries:
        master = run.summaries["clock_master"]
        # A master whose time stepped (step_clock) has no one offset for the run.
        if master.get("clock_steps"):
            return None
        return master.get("global_minus_monotonic_us")
    for s in run.summaries.values():
        if "time_source" in s:
            return s["time_source"].get("global_minus_monotonic_us")
    return None


def compute_metrics(run):
    edges = run.edge_series()
    per_edge = {}
    for (i, j, r), (t, d) in edges.items():
        e = np.abs(d - r)
        final = e[t >= run.duration - FINAL_WINDOW_S]
        per_edge[f"{i}-{j}"] = {"r_ij_m": r, "rms_m": float(np.sqrt(np.mean(e ** 2))),
                                "final_m": float(np.mean(final)) if len(final) else None}
    all_e = np.concatenate([np.abs(d - r) for (i, j, r), (t, d) in edges.items()]) if edges else []
    finals = [e["final_m"] for e in per_edge.values() if e["final_m"] is not None]
    t = run.experiment_times()
    clearance = None
    if run.obstacles and len(t):
        clearance = min(float(np.min(np.linalg.norm(run.position_at(v, t) - c, axis=1) - rad))
                        for v in run.truth for c, rad in run.obstacles)
    # Separation is between vehicles in the plane (Run.plane_ids).
    pairs = run.pair_distances(t) if len(t) else {}
    separation = min(float(np.min(d)) for d in pairs.values()) if pairs else None
    rows = [r for rs in run.nodes.values() for r in rs]
    solve = [float(r["solve_ms"]) for r in rows]
    ages = [float(r["measurement_age_ms"]) for r in rows if r["measurement_age_ms"] != ""]
    delays = [float(r["delay_us"]) for rs in run.rx.values() for r in rs]
    # Per link (sender → receiver vehicle): on several hosts, per host pair.
    by_link = {}
    for v, rs in run.rx.items():
        for r in rs:
            by_link.setdefault(f"{r['from']}->{v}", []).append(float(r["delay_us"]))
    # How old each live neighbour's plan was when a solve used it (logs
    # before this column have none).
    plan_ages = [float(a) for r in rows
                 for a, st in zip((r.get("neighbour_plan_ages_ms") or "").split(" "),
                                  (r.get("neighbour_states") or "").split(" "))
                 if a != "" and st in ("fresh", "stale")]
    mode = run.info.get("mode", "processes")
    # Sync error (processes on one host): every node's clock offset (global −
    # local, at each StatePlan it received) against the master's, from its
    # summary; on several machines the clocks differ and it is not measurable
    # here (namespace hosts of scripts/hosts share this machine's: same_clock).
    sync = None
    truth_offset = _master_offset(run)
    same_clock = not run.info.get("hosts") or run.info.get("same_clock")
    if mode == "processes" and truth_offset is not None and same_clock:
        errs = [abs(float(r["clock_offset_us"]) - truth_offset) for rs in run.rx.values() for r in rs]
        if errs:
            sync = {"p50": _pct(errs, 0.5), "p99": _pct(errs, 0.99)}
    fleet_mode = run.facts.get("mode", "decentralized")
    # A centralized run sends no StatePlans: its one controller has them all.
    sent = 0 if fleet_mode == "centralized" else sum(
        len(run.nodes[v]) * sum(1 for w in run.fleet.values()
                                for n in w["neighbours"] if int(n["id"]) == v)
        for v in run.fleet)
    rejected = sum(run.summaries.get(f"node_{v}", {}).get("datagrams", {}).get("rejected", 0)
                   for v in run.fleet)
    accepted = len(delays)
    codes_file = run.dir / "exit_codes.yaml"
    codes = yaml.safe_load(codes_file.read_text()) if codes_file.exists() else {}
    # Section 2.5's figure of merit: the angle error after 5 s (angle-only runs).
    angle_error = None
    refs = [float(r["ref_x"]) for v, rs in run.nodes.items() for r in rs
            if r["ref_x"] != "" and run.fleet[v]["role"] == "leader"]
    angle_ids = [v for v, (_, y) in run.track_rows.items() if y < 0]  # positions (θ, 0)
    if angle_ids and refs and len(t):
        late = t[t >= 5.0]
        if len(late):
            angle_error = max(float(np.max(np.abs(run.position_at(v, late)[:, 0] - refs[-1])))
                              for v in angle_ids)
    return {
        "scenario": run.info.get("scenario", run.dir.name),
        "mode": mode,
        "fleet_mode": fleet_mode,
        "duration_s": run.duration,
        "vehicles": len(run.fleet),
        "steps": len(rows),
        "tracking_rms_m": _tracking(run, 0.0),
        "tracking_rms_steady_m": _tracking(run, run.duration / 2),
        "formation_error_rms_m": float(np.sqrt(np.mean(np.square(all_e)))) if len(all_e) else None,
        "formation_error_final_m": float(np.mean(finals)) if finals else None,
        "formation_error_sum_final_m": float(np.sum(finals)) if finals else None,
        "formation_edges": per_edge,
        "min_obstacle_clearance_m": clearance,
        "angle_error_max_after_5s_rad": angle_error,
        "min_separation_m": separation,
        "closed_loop_cost": _closed_loop_cost(run),
        "solve_ms": {"p50": _pct(solve, 0.5), "p99": _pct(solve, 0.99),
                     "max": max(solve) if solve else None},
        "deadline_misses": sum(int(rs[-1]["missed"]) for rs in run.nodes.values() if rs),
        "solver_failures": sum(1 for r in rows if r["fallback"] == "1"),
        "comm_delay_us": {"p50": _pct(delays, 0.5), "p99": _pct(delays, 0.99)},
        "comm_delay_by_link_us": {k: {"p50": _pct(d, 0.5), "p99": _pct(d, 0.99), "n": len(d)}
                                  for k, d in sorted(by_link.items())},
        "plan_age_at_use_ms": {"p50": _pct(plan_ages, 0.5), "p99": _pct(plan_ages, 0.99)},
        "measurement_age_ms": {"p50": _pct(ages, 0.5), "max": max(ages) if ages else None},
        "sync_error_us": sync if sync else {"p50": None, "p99": None},
        "packets": {"sent": sent, "received": accepted, "rejected": rejected},
        "exit_codes": codes,
        "nodes": {f"node_{v}": _node_stats(rs, run.period) for v, rs in run.nodes.items()},
    }


def _node_stats(rows, period_s):
    solve = [float(r["solve_ms"]) for r in rows]
    p99 = _pct(solve, 0.99)
    return {"steps": len(rows), "missed": int(rows[-1]["missed"]) if rows else None,
            # A follower's first step waits for a neighbour's plan (until
            # then its vehicle stands at neutral); later, a node that synced late.
            "first_step_s": float(rows[0]["t_s"]) if rows else None,
            "solve_ms_p50": _pct(solve, 0.5), "solve_ms_p99": p99,
            "solve_ms_max": max(solve) if solve else None,
            "p99_share_of_period": p99 / (period_s * 1e3) if solve else None}


# ---------------------------------------------------------------- plots

def _plots(run, metrics):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    made = {}

    def save(fig, name, title):
        fig.tight_layout()
        fig.savefig(run.dir / name, dpi=110)
        plt.close(fig)
        made[name] = title

    if all(m in NOT_IN_PLANE for m in run.models.values()):
        # Angle-only vehicles (section 2.5, Fig.11): θ against time; rig
        # motors (section 3.2.1): the wheel angle φ; bench fans: V̄.
        fig, ax = plt.subplots(figsize=(7, 3.5))
        for v, (ts, xy) in run.truth.items():
            sel = (ts >= 0) & (ts <= run.duration)
            ax.plot(ts[sel], xy[sel, 0], lw=1.3, label=f"θ_{v}")
        for v, rows in run.nodes.items():
            ref = [(float(r["t_s"]), float(r["ref_x"])) for r in rows if r["ref_x"] != ""]
            if ref:
                a = np.array(ref)
                ax.plot(a[:, 0], a[:, 1], "k--", lw=1, label=f"reference {v}")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("θ (rad)")
        ax.legend(fontsize=7)
        ax.set_title("angles (ground truth), Fig.11")
        save(fig, "paths.png", "Angles and reference")
        return _plots_common(run, metrics, plt, save, made)
    # Paths with the reference and the obstacles (the thesis's figures).
    fig, ax = plt.subplots(figsize=(6, 6))
    for c, r in run.obstacles:
        ax.add_patch(plt.Circle(c, r, color="0.6", alpha=0.5, label="obstacle"))
    for v, rows in run.nodes.items():
        ref = [(float(r["ref_x"]), float(r["ref_y"])) for r in rows if r["ref_x"] != ""]
        if ref:
            a = np.array(ref)
            ax.plot(a[:, 0], a[:, 1], "k--", lw=1, label=f"reference {v}")
    for v, (ts, xy) in run.truth.items():
        sel = (ts >= 0) & (ts <= run.duration)
        if sel.any():
            ax.plot(xy[sel, 0], xy[sel, 1], lw=1.3, label=f"vehicle {v}")
            ax.plot(xy[sel, 0][0], xy[sel, 1][0], "o", ms=4, color=ax.lines[-1].get_color())
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(fontsize=7, loc="best")
    ax.set_title("paths (ground truth), start marked")
    save(fig, "paths.png", "Paths with reference and obstacles")
    return _plots_common(run, metrics, plt, save, made)


def _plots_common(run, metrics, plt, save, made):
    edges = run.edge_series()
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for (i, j, r), (t, d) in edges.items():
        ax.plot(t, np.abs(d - r), lw=1, label=f"{i}–{j}")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("|‖p_i − p_j‖ − r_ij| (m)")
    ax.set_title("formation error per edge (62)")
    if edges:
        ax.legend(fontsize=7)
    else:
        ax.text(0.5, 0.5, "no formation edges", transform=ax.transAxes, ha="center")
    save(fig, "formation_error.png", "Formation error vs time")

    fig, ax = plt.subplots(figsize=(7, 3.5))
    for (i, j, r), (t, d) in edges.items():
        line, = ax.plot(t, d, lw=1, label=f"‖p_{i} − p_{j}‖")
        ax.axhline(r, ls=":", color=line.get_color())
    ax.set_xlabel("t (s)")
    ax.set_ylabel("distance (m)")
    ax.set_title("distances to neighbours (dotted: r_ij)")
    if edges:
        ax.legend(fontsize=7)
    else:
        ax.text(0.5, 0.5, "no formation edges", transform=ax.transAxes, ha="center")
    save(fig, "neighbour_distances.png", "Distances to neighbours vs time")

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.5))
    all_solve = []
    for v, rows in run.nodes.items():
        if rows:
            s = [float(r["solve_ms"]) for r in rows]
            a1.plot([float(r["t_s"]) for r in rows], s, lw=0.8, label=f"node {v}")
            all_solve += s
    a1.axhline(run.period * 1e3, color="r", ls="--", lw=1, label="δ")
    a1.set_xlabel("t (s)")
    a1.set_ylabel("solve time (ms)")
    a1.legend(fontsize=7)
    if all_solve:
        a2.hist(all_solve, bins=40)
    a2.set_xlabel("solve time (ms)")
    a2.set_ylabel("steps")
    kind = ("joint step's measured time" if metrics["fleet_mode"] == "centralized"
            else "modeled compute time" if metrics["mode"] == "lockstep" else "Ipopt wall time")
    fig.suptitle(f"solve time ({kind}), Fig.102")
    save(fig, "solve_time.png", "Solve time vs time and histogram")

    fig, ax = plt.subplots(figsize=(6, 3.5))
    delays = [float(r["delay_us"]) for rs in run.rx.values() for r in rs]
    # Per link (sender → receiver vehicle): on several hosts, per host pair.
    by_link = {}
    for v, rs in run.rx.items():
        for r in rs:
            by_link.setdefault(f"{r['from']}->{v}", []).append(float(r["delay_us"]))
    if delays:
        ax.hist(delays, bins=40)
    else:
        ax.text(0.5, 0.5, "no StatePlans exchanged", transform=ax.transAxes, ha="center")
    ax.set_xlabel("one-way StatePlan delay (µs)")
    ax.set_ylabel("packets")
    ax.set_title("communication delay, Fig.101")
    save(fig, "comm_delay.png", "Communication delay histogram")

    fig, ax = plt.subplots(figsize=(7, 3.5))
    for v, rows in run.nodes.items():
        if rows:
            aged = [r for r in rows if r["measurement_age_ms"] != ""]
            ax.plot([float(r["t_s"]) for r in aged], [float(r["measurement_age_ms"]) for r in aged],
                    lw=0.8, label=f"node {v}")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("measurement age at t_s (ms)")
    ax.legend(fontsize=7)
    ax.set_title("age of the latest measurement at each step")
    save(fig, "measurement_age.png", "Measurement age")

    fig, ax = plt.subplots(figsize=(7, 3.5))
    offset = _master_offset(run)
    if not any(run.rx.values()):
        ax.text(0.5, 0.5, "no StatePlans received (a centralized run)", transform=ax.transAxes,
                ha="center")
    elif metrics["mode"] == "processes" and offset is not None and not run.info.get("hosts"):
        for v, rs in run.rx.items():
            if rs:
                ax.plot([int(r["t_us"]) * 1e-6 for r in rs],
                        [float(r["clock_offset_us"]) - offset for r in rs], lw=0.8, label=f"node {v}")
        ax.legend(fontsize=7)
    else:
        ax.text(0.5, 0.5, "one exact clock (lockstep)" if metrics["mode"] == "lockstep"
                else "not measurable across hosts", transform=ax.transAxes, ha="center")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("estimated − true offset (µs)")
    ax.set_title("clock synchronization error")
    save(fig, "sync_error.png", "Synchronization error")
    return made


def _fmt(v, scale=1.0, unit="", digits=3):
    return "–" if v is None else f"{v * scale:.{digits}g}{unit}"


def write_report(run_dir):
    """Writes metrics.json, the plots and report.md; returns the metrics."""
    run = Run(run_dir)
    metrics = compute_metrics(run)
    (run.dir / "metrics.json").write_text(json.dumps(metrics, indent=2, sort_keys=False) + "\n")
    plots = _plots(run, metrics)
    m = metrics
    clc = m["closed_loop_cost"]
    lines = [f"# {m['scenario']} ({m['mode']}, {m['fleet_mode']})", "",
             f"Re-run: `{run.info.get('command', 'scripts/experiment ' + m['scenario'])}`", "",
             "| metric | value |", "|---|---|",
             f"| duration | {m['duration_s']} s, {m['vehicles']} vehicles, {m['steps']} node steps |",
             f"| tracking RMS (leader vs reference), run / second half | "
             f"{_fmt(m['tracking_rms_m'], 100, ' cm')} / {_fmt(m['tracking_rms_steady_m'], 100, ' cm')} |",
             f"| formation error (62), RMS / mean over last 5 s / sum over edges | "
             f"{_fmt(m['formation_error_rms_m'], 100, ' cm')} / {_fmt(m['formation_error_final_m'], 100, ' cm')}"
             f" / {_fmt(m['formation_error_sum_final_m'], 100, ' cm')} |",
             f"| min obstacle clearance | {_fmt(m['min_obstacle_clearance_m'], 1, ' m')} |",
             f"| max angle error after 5 s (angle-only runs) | {_fmt(m['angle_error_max_after_5s_rad'], 1, ' rad')} |",
             f"| min separation between vehicles | {_fmt(m['min_separation_m'], 1, ' m')} |",
             f"| closed-loop cost (the thesis's terms on the ground truth) | "
             f"{_fmt(clc['total'] if clc else None, 1, '', 4)} |",
             f"| solve time p50 / p99 / max | {_fmt(m['solve_ms']['p50'], 1, ' ms')} / "
             f"{_fmt(m['solve_ms']['p99'], 1, ' ms')} / {_fmt(m['solve_ms']['max'], 1, ' ms')} |",
             f"| deadline misses / solver failures | {m['deadline_misses']} / {m['solver_failures']} |",
             f"| comm delay p50 / p99 | {_fmt(m['comm_delay_us']['p50'], 1, ' µs')} / "
             f"{_fmt(m['comm_delay_us']['p99'], 1, ' µs')} |",
             f"| neighbour plan age at use p50 / p99 | {_fmt(m['plan_age_at_use_ms']['p50'], 1, ' ms')} / "
             f"{_fmt(m['plan_age_at_use_ms']['p99'], 1, ' ms')} |",
             f"| measurement age p50 / max | {_fmt(m['measurement_age_ms']['p50'], 1, ' ms')} / "
             f"{_fmt(m['measurement_age_ms']['max'], 1, ' ms')} |",
             f"| sync error p50 / p99 | {_fmt(m['sync_error_us']['p50'], 1, ' µs')} / "
             f"{_fmt(m['sync_error_us']['p99'], 1, ' µs')} |",
             f"| StatePlans sent / received / rejected | {m['packets']['sent']} / {m['packets']['received']}"
             f" / {m['packets']['rejected']} |",
             f"| exit codes | {', '.join(f'{k} {v}' for k, v in m['exit_codes'].items())} |", ""]
    if m["formation_edges"]:
        lines += ["| edge | r_ij | RMS | mean, last 5 s |", "|---|---|---|---|"]
        for k, e in m["formation_edges"].items():
            lines.append(f"| {k} | {e['r_ij_m']} m | {_fmt(e['rms_m'], 100, ' cm')} | {_fmt(e['final_m'], 100, ' cm')} |")
        lines.append("")
    if m["mode"] == "lockstep" and m["fleet_mode"] == "centralized":
        lines += ["In lockstep the centralized controller's step time is its joint solve's "
                  "wall time on this machine (there is no fitted compute model for a joint "
                  "problem), so this run is not reproducible to the step. The clock is exact, "
                  "so there is no sync error.", ""]
    elif m["mode"] == "lockstep":
        lines += ["In lockstep the solve time is the modeled compute time the run charged "
                  "(`lockstep` in the scenario); Ipopt's wall time on this machine is in "
                  "`wall_clock.yaml`. The clock is exact, so there is no sync error.", ""]
    for name, title in plots.items():
        lines += [f"## {title}", "", f"![{title}]({name})", ""]
    (run.dir / "report.md").write_text("\n".join(lines))
    return metrics
