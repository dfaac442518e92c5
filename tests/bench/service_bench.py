#!/usr/bin/env python3
"""Latency and capacity of the three gaitcast services on this host (docs/services.md).

Starts gaitcast-prediction, gaitcast-estimator and gaitcast-encoder-bridge (synthetic subjects)
plus gaitcast-service-probe on a private DDS domain, all with the loopback-only QoS built in
code (the environment variables that could select a networked profile are removed), and
prints one markdown table per experiment:

  latency   1 subject, bridge at 100 Hz and 500 Hz: end-to-end latency from a JointState's
            publication to the arrival of the GaitEvents computed from it (p50, p99, max)
  capacity  N subjects at 100 Hz: missed steps (an estimate published later than 10 ms after
            its JointState, or never), latency, CPU of each service

  tests/bench/service_bench.py --build build --latency --capacity 10,30,50,70 --transports udp,udp+shm

--json FILE also writes every row there: {"latency": [...], "capacity": [...]}, a capacity row being
{"subjects", "offered_steps", "estimated_steps", "missed_late", "missed_never", "shed",
 "min_subject_rate_hz", "max_estimate_age_ms", "e2e_p50_ms", "e2e_p99_ms", ...} (issue 13 item 5):
  offered_steps    JointStates offered to the estimator in the window (each subject's joint_seq span)
  estimated_steps  fresh GaitStates (not bridging a gap) received in the window
  missed_late      ... published later than 10 ms after their JointState; missed_never: never estimated
  shed             superseded samples the estimator dropped on purpose (ServiceStatus.dropped, its
                   rate over the window times the window)
  min_subject_rate_hz  the least-served subject's fresh GaitStates per second (0 if one never appeared)
  max_estimate_age_ms  worst age of the newest GaitEvents a controller holds (now - the JointState
                   publication it came from), over subjects and the window
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from gaitcast_loopback import loopback_env, make_model  # noqa: E402

CLK_TCK = os.sysconf("SC_CLK_TCK")


def cpu_seconds(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / CLK_TCK  # utime + stime


class EventsClient(threading.Thread):
    """One /events reader, as a browser tab is: counts the frames it receives (in the measured
    window only) and keeps the last one, to check the rate and that every subject is in it."""

    def __init__(self, url):
        super().__init__(daemon=True)
        self.url, self.frames, self.last, self.counting, self.error = url, 0, None, False, None

    def run(self):
        try:
            with urllib.request.urlopen(self.url, timeout=10) as stream:
                for line in stream:
                    if line.startswith(b"data: "):
                        self.last = line
                        self.frames += self.counting
        except Exception as e:  # reported in the row; the services' numbers stay valid
            self.error = str(e)


def start_dashboard(args, b, model, common, log_path):
    """gaitcast-dashboard on any free port, at --dashboard-nice or SCHED_IDLE, and one /events
    client; returns (process, client, log) once it serves."""
    log = open(log_path, "w")
    # log level info: its "serving http://127.0.0.1:PORT/" line says the port it got.
    prio = ["chrt", "--idle", "0"] if args.dashboard_idle else ["nice", "-n", str(args.dashboard_nice)]
    cmd = (prio + [f"{b}/gaitcast-dashboard", "--model", model, "--port", "0"]
           + common[:common.index("--log-level")] + ["--log-level", "info"]
           + [a for kv in args.dashboard_set for a in ("--set", kv)])
    proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=loopback_env())
    deadline = time.monotonic() + 20
    port = None
    while port is None and time.monotonic() < deadline and proc.poll() is None:
        m = re.search(r"serving http://127\.0\.0\.1:(\d+)/", open(log_path).read())
        port = m and int(m.group(1))
        time.sleep(0.05)
    if port is None:
        proc.kill()
        raise RuntimeError(f"gaitcast-dashboard did not start (log {log_path})")
    client = EventsClient(f"http://127.0.0.1:{port}/events")
    if not args.dashboard_no_client:  # without a client it builds no frames: only its readers cost
        client.start()
    return proc, client, log


def dashboard_result(client, window_s, subjects):
    last = json.loads(client.last[6:]) if client.last else {}
    return {"frames_hz": round(client.frames / window_s, 2), "subjects_in_last_frame": len(last.get("subjects", [])),
            "subjects_expected": subjects, "error": client.error}


def run_case(args, model, work, domain, subjects, rate, transports, workers, extra=0, extra_s=0.0, dashboard=False):
    """`extra` more subjects (a second bridge, prefix x) for the first warmup + extra_s seconds;
    then the window starts 2 s after they stopped (recovery from an overload). `dashboard`: a
    gaitcast-dashboard with one /events client beside the services for the whole case."""
    b = args.build + "/bin"
    common = ["--domain", str(domain), "--set", f"dds.transports={transports}", "--log-level", "warn"]
    logs = {}
    procs = {}

    def start(name, cmd):
        logs[name] = open(os.path.join(work, f"{name}-{domain}.log"), "w")
        if args.nice:  # the other users' processes keep running; this only weighs the scheduler
            cmd = ["nice", "-n", str(args.nice)] + cmd
        procs[name] = subprocess.Popen(cmd, stdout=logs[name], stderr=subprocess.STDOUT, env=loopback_env())

    try:
        start("prediction", [f"{b}/gaitcast-prediction", "--model", model] + common)
        start("estimator", [f"{b}/gaitcast-estimator", "--model", model, "--workers", str(workers)] + common
              + [a for kv in args.estimator_set for a in ("--set", kv)])
        if dashboard:
            procs["dashboard"], sse, logs["dashboard"] = start_dashboard(
                args, b, model, common, os.path.join(work, f"dashboard-{domain}.log"))
        time.sleep(1.0)
        warmup = args.warmup + 0.5 + (extra_s + 120.0 if extra else 0.0)  # with extra: --start-file starts it
        total = warmup + args.duration + 0.5 + (extra_s + 60.0 if extra else 0.0)  # with extra: stopped by us
        start("bridge", [f"{b}/gaitcast-encoder-bridge", "--synthetic", str(subjects), "--rate", str(rate),
                         "--duration", str(total), "--set", "bridge.wait_for_readers=1",
                         "--set", f"bridge.stagger_slots={args.stagger}"] + common)
        if extra:
            start("bridge-extra", [f"{b}/gaitcast-encoder-bridge", "--synthetic", str(extra), "--rate", str(rate),
                                   "--duration", str(args.warmup + extra_s), "--set", "bridge.wait_for_readers=1",
                                   "--set", "synthetic.prefix=x", "--set", "service.instance=extra",
                                   "--set", f"bridge.stagger_slots={args.stagger}"] + common)
            # Its duration runs from its first sample (start-up, discovery): wait for its end, then
            # measure from 2 s after it.
        start_file = os.path.join(work, f"start-{domain}")
        probe = subprocess.Popen((["nice", "-n", str(args.nice)] if args.nice else []) + [f"{b}/gaitcast-service-probe", "--domain", str(domain), "--warmup",
                                  str(warmup), "--duration", str(args.duration), "--decimation",
                                  str(int(round(rate / 100))), "--transports", transports, "--subjects", str(subjects)]
                                 + (["--no-states"] if args.events_only else [])
                                 + (["--prefix", "synth", "--start-file", start_file] if extra else []),
                                 stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=loopback_env())
        if extra:
            procs["bridge-extra"].wait(timeout=args.warmup + extra_s + 120)
            time.sleep(2.0)
            open(start_file, "w").close()
        else:
            time.sleep(warmup)
        procs["probe"] = probe
        cpu0 = {n: cpu_seconds(p.pid) for n, p in procs.items() if p.poll() is None}
        if dashboard:
            sse.counting = True
        t0 = time.monotonic()
        time.sleep(max(args.duration - 0.3, 0.1))  # CPU read while the probe still measures
        elapsed = time.monotonic() - t0
        if dashboard:
            sse.counting = False
        cpu = {n: (cpu_seconds(p.pid) - cpu0[n]) / elapsed for n, p in procs.items() if n in cpu0 and p.poll() is None}
        del procs["probe"]
        out, _ = probe.communicate(timeout=30)
        exits = {}
        if not extra:
            procs["bridge"].wait(timeout=total + 30)
        for n in ("estimator", "prediction", "bridge") + (("bridge-extra",) if extra else ()) + (
                ("dashboard",) if dashboard else ()):
            procs[n].terminate()
            try:
                exits[n] = procs[n].wait(timeout=20)
            except subprocess.TimeoutExpired:  # must not happen: the services cut a hung shutdown at 10 s
                procs[n].kill()
                exits[n] = "killed"
    except BaseException:  # never leave services running on the domain
        for pr in list(procs.values()) + ([probe] if "probe" in locals() else []):
            if pr.poll() is None:
                pr.kill()
        raise
    for f in logs.values():
        f.close()
    result = json.loads(out)
    result["cpu"] = cpu
    result["exits"] = exits
    if dashboard:
        result["dashboard"] = dashboard_result(sse, elapsed, subjects)
    bad = {n: c for n, c in exits.items() if c != 0}
    if bad:
        print(f"<!-- domain {domain}: unclean exits {bad}, logs in {work} -->", flush=True)
    return result


def status_rate_delta(r, key, field, duration):
    """A ServiceStatus counter's increase over the window, from its rate between the first and last status."""
    a, b = r.get("first_status", {}).get(key), r.get("status", {}).get(key)
    if not a or not b or b["stamp_ns"] <= a["stamp_ns"]:
        return None
    return round((b[field] - a[field]) / ((b["stamp_ns"] - a["stamp_ns"]) * 1e-9) * duration)


HEALTH = ["starting", "ok", "degraded", "failed", "stopping"]  # msg::HealthState


def capacity_row(n, transports, workers, r, duration):
    est = r["status"].get("estimator/main", {})
    return {"subjects": n, "transports": transports, "workers": workers,
            "offered_steps": r["offered_steps"], "estimated_steps": r["states"] - r["bridged"],
            "missed_late": r["late_steps"], "missed_never": r["missing_steps"],
            "shed": status_rate_delta(r, "estimator/main", "dropped", duration),
            "min_subject_rate_hz": round(r["min_subject_rate_hz"], 2),
            "max_estimate_age_ms": round(r["max_estimate_age_ms"], 2),
            "e2e_p50_ms": round(r["e2e_p50_us"] / 1000, 3), "e2e_p99_ms": round(r["e2e_p99_us"] / 1000, 3),
            "estimator_step_p99_us": est.get("latency_p99_us", 0), "estimator_health": HEALTH[est["health"]] if "health" in est else None,
            "estimator_detail": est.get("detail"), "cpu": r["cpu"], "status_first": r.get("first_status"),
            "status_last": r.get("status")}


def recovery_time(series):
    """From the services' own status: the extra bridge's STOPPING status (the load drop) to the end
    of the estimator's first status period from which on it shed < 1 % of what it published (1 s steps)."""
    drop = [e["t_s"] for e in series.get("encoder-bridge/extra", []) if e["health"] == HEALTH.index("stopping")]
    est = series.get("estimator/main", [])
    if not drop or len(est) < 2:
        return None
    recovered = None
    for prev, e in zip(est, est[1:]):
        if e["t_s"] <= drop[0]:
            continue
        if (e["dropped"] - prev["dropped"]) * 100 < max(e["published"] - prev["published"], 1):
            recovered = recovered if recovered is not None else e["t_s"]
        else:
            recovered = None
    return None if recovered is None else round(recovered - drop[0], 2)


def latency_row(rate, transports, r):
    return {"rate_hz": rate, "transports": transports, "events": r["events"],
            "e2e_p50_ms": round(r["e2e_p50_us"] / 1000, 3), "e2e_p99_ms": round(r["e2e_p99_us"] / 1000, 3),
            "e2e_max_ms": round(r["e2e_max_us"] / 1000, 3), "state_p50_ms": round(r["state_p50_us"] / 1000, 3),
            "state_p99_ms": round(r["state_p99_us"] / 1000, 3), "missed_steps": r["missed_steps"]}


def median(xs):
    xs = sorted(xs)
    return (xs[(len(xs) - 1) // 2] + xs[len(xs) // 2]) / 2 if xs else float("nan")


def dashboard_cost(args, model, work, domain, transports, rows, save):
    """The dashboard's cost on the services: pairs of cases (without, with), alternating so that
    a change of the host's other load falls on both; medians over the repeats."""
    n = args.dashboard_cost
    prio = "SCHED_IDLE" if args.dashboard_idle else f"nice {args.dashboard_nice}"
    clients = "no /events client" if args.dashboard_no_client else "one /events client"
    print(f"## Dashboard cost, {n} subjects at 100 Hz ({transports}; dashboard at {prio}, "
          f"{clients}; {args.repeats} alternating pairs)\n")
    print("| case | dashboard | e2e p50 ms | e2e p99 ms | missed | CPU estimator | CPU prediction | CPU dashboard "
          "| frames Hz | subjects in frame |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for i in range(args.repeats):
        for with_dash in (False, True):
            r = run_case(args, model, work, domain, n, 100, transports, args.workers, dashboard=with_dash)
            domain += 1
            row = capacity_row(n, transports, args.workers, r, args.duration)
            row.update({"repeat": i, "dashboard": r.get("dashboard"), "with_dashboard": with_dash})
            rows["dashboard_cost"].append(row)
            save()
            d, cpu = r.get("dashboard") or {}, r["cpu"]
            print(f"| {i + 1} | {'yes' if with_dash else 'no'} | {row['e2e_p50_ms']:.2f} | {row['e2e_p99_ms']:.2f} | "
                  f"{r['missed_steps']} | {cpu.get('estimator', 0):.0%} | {cpu.get('prediction', 0):.0%} | "
                  f"{cpu.get('dashboard', 0):.0%} | {d.get('frames_hz', '-')} | {d.get('subjects_in_last_frame', '-')} |"
                  if with_dash else
                  f"| {i + 1} | no | {row['e2e_p50_ms']:.2f} | {row['e2e_p99_ms']:.2f} | {r['missed_steps']} | "
                  f"{cpu.get('estimator', 0):.0%} | {cpu.get('prediction', 0):.0%} | - | - | - |", flush=True)
    med = {w: {k: median([r[k] for r in rows["dashboard_cost"] if r["with_dashboard"] == w])
               for k in ("e2e_p50_ms", "e2e_p99_ms")} for w in (False, True)}
    change = 100.0 * (med[True]["e2e_p99_ms"] / med[False]["e2e_p99_ms"] - 1.0)
    rows["dashboard_cost_summary"] = {"median_without": med[False], "median_with": med[True], "p99_change_pct": round(change, 1)}
    save()
    print(f"\nmedians: without {med[False]['e2e_p50_ms']:.2f} / {med[False]['e2e_p99_ms']:.2f} ms, with "
          f"{med[True]['e2e_p50_ms']:.2f} / {med[True]['e2e_p99_ms']:.2f} ms (p50 / p99): p99 {change:+.1f} %\n", flush=True)


def fmt_us(x):
    return f"{x / 1000:.2f}"


def main():
    # SIGTERM as an exception too, so run_case's handler stops the services it started.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default="build")
    p.add_argument("--model", help="model file (default: train one on synthetic subjects)")
    p.add_argument("--domain", type=int, default=220, help="first DDS domain id (one per case)")
    p.add_argument("--duration", type=float, default=15.0, help="measured seconds per case")
    p.add_argument("--warmup", type=float, default=4.0, help="ignored seconds per case (start-up searches)")
    p.add_argument("--latency", action="store_true", help="1 subject at 100 Hz and 500 Hz")
    p.add_argument("--capacity", default="", help="comma-separated subject counts at 100 Hz")
    p.add_argument("--transports", default="udp", help="comma-separated: udp, udp+shm")
    p.add_argument("--workers", type=int, default=0, help="estimator.workers (0 = cores)")
    p.add_argument("--nice", type=int, default=0,
                   help="run every process at this nice value (e.g. -10 on a host shared with other load)")
    p.add_argument("--stagger", type=int, default=1, help="bridge.stagger_slots (1 = all subjects at once)")
    p.add_argument("--json", help="also write the rows to this file (see above)")
    p.add_argument("--estimator-set", action="append", default=[], metavar="KEY=VALUE",
                   help="extra estimator setting (repeatable), e.g. estimator.max_steps_per_s=6000")
    p.add_argument("--recovery", default="",
                   help="TOTAL,REMAINING: TOTAL subjects for --overload-s s, then REMAINING; the window starts 2 s "
                        "after the load dropped (rows under 'recovery': is everyone at full rate again?)")
    p.add_argument("--overload-s", type=float, default=10.0, help="overload phase of --recovery, s (after the warm-up)")
    p.add_argument("--events-only", action="store_true",
                   help="the probe reads GaitEvents, not GaitState: a step counts as estimated when its GaitEvents "
                        "arrive, late when the prediction service published them > 10 ms after the JointState "
                        "(above ~3000 states/s the probe's GaitState reader itself fell behind)")
    p.add_argument("--dashboard-cost", type=int, default=0, metavar="SUBJECTS",
                   help="SUBJECTS at 100 Hz without and with gaitcast-dashboard (one /events client), alternating "
                        "--repeats times in this run: each case's latency and the medians side by side")
    p.add_argument("--repeats", type=int, default=3, help="pairs of cases of --dashboard-cost")
    p.add_argument("--dashboard-nice", type=int, default=10, help="nice of the dashboard")
    p.add_argument("--dashboard-set", action="append", default=[], metavar="KEY=VALUE",
                   help="extra dashboard setting, e.g. dashboard.topics=full (repeatable)")
    p.add_argument("--dashboard-no-client", action="store_true",
                   help="no /events client: the dashboard only reads DDS (no frames built)")
    p.add_argument("--dashboard-idle", action="store_true",
                   help="run the dashboard under SCHED_IDLE (chrt --idle 0) instead of nice")
    args = p.parse_args()
    rows = {"command": " ".join(sys.argv), "cores": os.cpu_count(), "load": os.getloadavg()[0],
            "estimator_set": args.estimator_set,
            "events_only": args.events_only, "latency": [], "capacity": [], "recovery": [],
            "dashboard_cost": []}

    def save():
        if args.json:
            with open(args.json, "w") as f:
                json.dump(rows, f, indent=1)

    work = tempfile.mkdtemp(prefix="gaitcast-bench-")
    model = args.model or make_model(args.build + "/bin", work)
    domain = args.domain
    print(f"# gaitcast service benchmark ({os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}, nice {args.nice}, "
          f"bridge.stagger_slots {args.stagger}), logs in {work}\n")
    print("command: " + " ".join(sys.argv) + "\n")
    for transports in args.transports.split(","):
        if args.latency:
            print(f"## End-to-end latency, JointState publication -> GaitEvents arrival ({transports})\n")
            print("| bridge rate | events | p50 ms | p99 ms | max ms | state p50 ms | state p99 ms | missed steps |")
            print("|---|---|---|---|---|---|---|---|")
            for rate in (100, 500):
                r = run_case(args, model, work, domain, 1, rate, transports, args.workers)
                domain += 1
                rows["latency"].append(latency_row(rate, transports, r))
                save()
                print(f"| {rate} Hz | {r['events']} | {fmt_us(r['e2e_p50_us'])} | {fmt_us(r['e2e_p99_us'])} | "
                      f"{fmt_us(r['e2e_max_us'])} | {fmt_us(r['state_p50_us'])} | {fmt_us(r['state_p99_us'])} | "
                      f"{r['missed_steps']} |", flush=True)
            print()
        if args.capacity:
            print(f"## Capacity at 100 Hz per subject ({transports}, estimator.workers={args.workers})\n")
            print("| subjects | offered | estimated | missed (late + never) | shed | min subject Hz | max age ms | "
                  "e2e p50 ms | e2e p99 ms | estimator step p99 us | CPU estimator | CPU prediction | CPU bridge |")
            print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
            for n in [int(x) for x in args.capacity.split(",")]:
                r = run_case(args, model, work, domain, n, 100, transports, args.workers)
                domain += 1
                row = capacity_row(n, transports, args.workers, r, args.duration)
                rows["capacity"].append(row)
                save()
                cpu = r["cpu"]
                print(f"| {n} | {row['offered_steps']} | {row['estimated_steps']} | {r['missed_steps']} "
                      f"({row['missed_late']} + {row['missed_never']}) | {row['shed']} | "
                      f"{row['min_subject_rate_hz']:.1f} | {row['max_estimate_age_ms']:.0f} | "
                      f"{row['e2e_p50_ms']:.2f} | {row['e2e_p99_ms']:.2f} | {row['estimator_step_p99_us']:.0f} | "
                      f"{cpu.get('estimator', 0):.0%} | {cpu.get('prediction', 0):.0%} | {cpu.get('bridge', 0):.0%} |",
                      flush=True)
            print()
        if args.dashboard_cost:
            dashboard_cost(args, model, work, domain, transports, rows, save)
            domain += 2 * args.repeats
        if args.recovery:
            total, remaining = (int(x) for x in args.recovery.split(","))
            print(f"## Recovery: {total} subjects for {args.overload_s:.0f} s, then {remaining}; measured from 2 s "
                  f"after the drop ({transports})\n")
            print("| subjects | offered | estimated | missed (late + never) | shed | min subject Hz | max age ms | "
                  "e2e p50 ms | e2e p99 ms | shed < 1 % after s | estimator health, detail |")
            print("|---|---|---|---|---|---|---|---|---|---|---|")
            r = run_case(args, model, work, domain, remaining, 100, transports, args.workers, total - remaining,
                         args.overload_s)
            domain += 1
            row = capacity_row(remaining, transports, args.workers, r, args.duration)
            row["overloaded_with"] = total
            row["overload_s"] = args.overload_s
            row["status_series"] = r.get("status_series")
            row["recovered_after_s"] = recovery_time(r.get("status_series") or {})
            rows["recovery"].append(row)
            save()
            first = (r.get("first_status") or {}).get("estimator/main", {})
            print(f"| {total} -> {remaining} | {row['offered_steps']} | {row['estimated_steps']} | "
                  f"{row['missed_late'] + row['missed_never']} ({row['missed_late']} + {row['missed_never']}) | "
                  f"{row['shed']} | {row['min_subject_rate_hz']:.1f} | {row['max_estimate_age_ms']:.0f} | "
                  f"{row['e2e_p50_ms']:.2f} | {row['e2e_p99_ms']:.2f} | {row['recovered_after_s']} | first {HEALTH[first.get('health', 0)]} "
                  f"'{first.get('detail')}', last {row['estimator_health']} '{row['estimator_detail']}' |", flush=True)
            print()


if __name__ == "__main__":
    sys.exit(main())
