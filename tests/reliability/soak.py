#!/usr/bin/env python3
"""Bounded soak of the three gaitcast services (issue 7 item 4; docs/reliability.md "Soak").

Starts gaitcast-prediction, gaitcast-estimator and gaitcast-encoder-bridge (--subjects
synthetic subjects at --rate Hz) plus gaitcast-soak-client (--clients horizon clients at
--client-rate Hz each, and loss accounting on gait_state / gait_events) on a private DDS
domain with the loopback-only QoS built in code (every environment variable that could select
a networked profile is removed). While it runs, samples the RSS of each service every
--rss-period seconds. At the end: prints a markdown report and a JSON line, and fails (exit 1)
unless
  - every service is still running and exits 0 on SIGTERM,
  - no step was missed: every JointState got its state, and at most --late-budget of them
    (default none) later than one period after it or shed by the estimator (G31: counted in its
    status' `dropped`; a never-estimated step it did not count fails always); a host stall (the machine not running a
    SCHED_FIFO 99 probe thread pinned to a CPU: hypervisor or kernel, nothing a process can
    prevent) that accounts for a delay or for skipped samples excuses them, and is reported,
  - no sample was lost on the reliable topics (gait_state and gait_events seq numbers, and no
    horizon request went unanswered within --timeout-ms),
  - memory is flat: RSS at the end minus RSS after the warm-up <= max(--rss-slack-mib,
    --rss-slack-pct of the start) for each service.

  tests/reliability/soak.py --build build --duration 3600          # by hand; .ci/run has CI's options
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from gaitcast_loopback import loopback_env, make_model, rss_kib  # noqa: E402


def rss_slope(samples):
    """Least-squares RSS growth (KiB per minute) over the second half of the samples: after
    start-up allocations have settled, a leak shows as a steady slope, a plateau as ~0."""
    half = samples[len(samples) // 2:]
    if len(half) < 3:
        return None
    n = len(half)
    mt = sum(t for t, _ in half) / n
    mr = sum(r for _, r in half) / n
    var = sum((t - mt) ** 2 for t, _ in half)
    if var == 0:
        return None
    return 60.0 * sum((t - mt) * (r - mr) for t, r in half) / var



def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default="build")
    p.add_argument("--model", help="model file (default: train one on synthetic subjects)")
    p.add_argument("--client", help="gaitcast-soak-client to use (default: the one in --build)")
    p.add_argument("--domain", type=int, default=231, help="DDS domain id (231-232: the soak's, system_support.hpp)")
    p.add_argument("--duration", type=float, default=120.0, help="measured seconds")
    p.add_argument("--warmup", type=float, default=8.0, help="seconds before counting and the first RSS")
    p.add_argument("--subjects", type=int, default=50)
    p.add_argument("--rate", type=int, default=100, choices=[100, 200, 500],
                   help="bridge rate per subject, Hz (the estimator runs at 100 Hz)")
    p.add_argument("--clients", type=int, default=10)
    p.add_argument("--client-rate", type=float, default=100.0, help="horizon requests per second per client")
    p.add_argument("--timeout-ms", type=int, default=200)
    p.add_argument("--transports", default="udp", choices=["udp", "udp+shm"])
    p.add_argument("--workers", type=int, default=0, help="estimator.workers (0 = cores)")
    p.add_argument("--set", action="append", default=[], metavar="SERVICE:KEY=VALUE",
                   help="extra --set for one service (prediction, estimator, bridge), repeatable")
    p.add_argument("--nice", type=int, default=0,
                   help="run the services and the client at this nice value (as tests/bench/service_bench.py "
                        "--nice; e.g. -15 on a host shared with other load)")
    p.add_argument("--client-nice", type=int, default=None,
                   help="nice value of the client (default: --nice); the clients stand for controllers, "
                        "which on a shared CPU should not outrank the estimator")
    p.add_argument("--rt-priority", type=int, default=0,
                   help="run the three services SCHED_FIFO at this priority (chrt -f; 1-99, root), as an "
                        "exoskeleton deployment would (deploy/systemd: CPUSchedulingPolicy=fifo); the client "
                        "stays at --nice")
    p.add_argument("--late-budget", type=float, default=0.0,
                   help="fraction of the steps that may be later than one period without a host stall "
                        "(default 0: none); never-estimated steps are never allowed")
    p.add_argument("--rss-period", type=float, default=5.0)
    p.add_argument("--rss-slack-mib", type=float, default=4.0)
    p.add_argument("--rss-slack-pct", type=float, default=5.0)
    args = p.parse_args()

    b = os.path.abspath(args.build) + "/bin"
    work = tempfile.mkdtemp(prefix="gaitcast-soak-")
    model = args.model or make_model(b, work)
    common = ["--domain", str(args.domain), "--set", f"dds.transports={args.transports}", "--log-level", "warn"]
    logs, procs = {}, {}

    niced = ["nice", "-n", str(args.nice)] if args.nice else []

    realtime = ["chrt", "-f", str(args.rt_priority)] if args.rt_priority else []

    def start(name, cmd):
        cmd = (realtime or niced) + cmd
        logs[name] = open(os.path.join(work, f"{name}.log"), "w")
        procs[name] = subprocess.Popen(cmd, stdout=logs[name], stderr=subprocess.STDOUT, env=loopback_env())

    total = args.warmup + args.duration
    extra = {"prediction": [], "estimator": [], "bridge": []}
    for item in args.set:
        service, _, assignment = item.partition(":")
        if service not in extra or "=" not in assignment:
            p.error(f"--set {item}: expected SERVICE:KEY=VALUE with SERVICE one of {', '.join(extra)}")
        extra[service] += ["--set", assignment]
    start("prediction", [f"{b}/gaitcast-prediction", "--model", model] + common + extra["prediction"])
    start("estimator", [f"{b}/gaitcast-estimator", "--model", model, "--workers", str(args.workers)] + common +
          extra["estimator"])
    time.sleep(1.0)
    start("bridge", [f"{b}/gaitcast-encoder-bridge", "--synthetic", str(args.subjects), "--rate", str(args.rate),
                     "--duration", str(total + 15), "--set", "bridge.wait_for_readers=1"] + common + extra["bridge"])
    # Two client processes: the monitor (loss and missed-step accounting, host stall probe) at
    # the services' priority, and the load (the horizon clients) at --client-nice, so the
    # load cannot starve the measurement.
    client_nice = args.nice if args.client_nice is None else args.client_nice
    client_cmd = [args.client or f"{b}/gaitcast-soak-client", "--domain", str(args.domain), "--warmup",
                  str(args.warmup), "--duration", str(args.duration), "--rate", str(args.client_rate),
                  "--subjects", str(args.subjects), "--timeout-ms", str(args.timeout_ms), "--transports",
                  args.transports, "--period-ms", "10", "--decimation", str(max(1, args.rate // 100))]

    def start_client(name, nice, extra_args):
        return subprocess.Popen((["nice", "-n", str(nice)] if nice else []) + client_cmd + extra_args,
                                stdout=subprocess.PIPE, stderr=open(os.path.join(work, f"{name}.log"), "w"),
                                env=loopback_env())
    client = start_client("monitor", args.nice, ["--clients", "0"])
    load = start_client("load", client_nice, ["--clients", str(args.clients), "--no-monitor"])
    t0 = time.monotonic()
    rss = {n: [] for n in procs}  # (seconds since start, KiB)
    next_sample = args.warmup
    while client.poll() is None:
        now = time.monotonic() - t0
        if now >= next_sample:
            for n, proc in procs.items():
                r = rss_kib(proc.pid)
                if r is not None:
                    rss[n].append((round(now, 1), r))
            next_sample += args.rss_period
        time.sleep(0.2)
    out = client.stdout.read()
    load_out = load.communicate(timeout=60)[0]
    for n, proc in procs.items():  # one last sample at the end of the measured time
        r = rss_kib(proc.pid)
        if r is not None:
            rss[n].append((round(time.monotonic() - t0, 1), r))
    running = {n: proc.poll() is None for n, proc in procs.items()}
    exits = {}
    for n in ("bridge", "estimator", "prediction"):
        procs[n].terminate()
        try:
            exits[n] = procs[n].wait(timeout=20)
        except subprocess.TimeoutExpired:
            procs[n].kill()
            exits[n] = "killed"
    for f in logs.values():
        f.close()
    try:
        r = json.loads(out)
        lr = json.loads(load_out)
    except json.JSONDecodeError:
        print(f"soak client failed (monitor exit {client.returncode}, load exit {load.returncode}); logs in {work}")
        return 1
    for k in ("clients", "requests_sent", "replies_ok", "replies_stale", "replies_other", "request_timeouts",
              "send_failed", "client_behind_rate", "request_rate_hz", "rtt_p50_us", "rtt_p99_us", "rtt_max_us"):
        r[k] = lr[k]

    failures = []
    for n, ok in running.items():
        if not ok:
            failures.append(f"{n} was not running at the end")
    for n, c in exits.items():
        if c != 0:
            failures.append(f"{n} exit {c}")
    # A late state the host stall probe accounts for (the hypervisor did not run the vCPU) is
    # reported, not failed: nothing the services do can prevent it (soak_client.cpp).
    missed = r["never_unexplained"] + r["late_unexplained"]
    steps = max(1, r["states_received"] - r["bridged_states"])
    late_allowed = int(args.late_budget * steps)
    # A step never estimated is either lost (a failure, always) or shed by the estimator: with a
    # newer sample of the subject queued while others wait, the older one is counted in
    # `dropped` and skipped (docs/method.md G31), already a period late; shed steps share the
    # late budget.
    shed_counted = r["status"].get("estimator/main", {}).get("dropped", 0)
    if r["never_unexplained"] > shed_counted:
        failures.append(f"{r['never_unexplained']} steps never estimated without a host stall, "
                        f"only {shed_counted} counted as shed by the estimator")
    if missed > late_allowed:
        failures.append(f"{r['late_unexplained']} steps later than one period and {r['never_unexplained']} shed "
                        f"without a host stall (budget {late_allowed} = {args.late_budget:g} of {steps})")
    if r["stall_probe_realtime_threads"] < r["stall_probe_cpus"] and (r["late_steps"] or r["never_estimated"]):
        failures.append("the host stall probe did not get SCHED_FIFO on every CPU (not root?): late states "
                        "cannot be told from service stalls")
    if r["states_lost"] or r["events_lost"]:
        failures.append(f"lost on reliable topics: {r['states_lost']} gait_state, {r['events_lost']} gait_events")
    if r["request_timeouts"] or r["send_failed"]:
        failures.append(f"horizon requests unanswered: {r['request_timeouts']} timeouts, {r['send_failed']} send failures")
    if r["subjects_seen"] < args.subjects:
        failures.append(f"only {r['subjects_seen']} of {args.subjects} subjects seen")
    rows = []
    for n in ("bridge", "estimator", "prediction"):
        samples = rss[n]
        if len(samples) < 2:
            failures.append(f"no RSS samples of {n}")
            continue
        start_kib, end_kib = samples[0][1], samples[-1][1]
        peak = max(s[1] for s in samples)
        limit = max(args.rss_slack_mib * 1024, args.rss_slack_pct / 100 * start_kib)
        grew = end_kib - start_kib
        if grew > limit:
            failures.append(f"{n} RSS grew {grew / 1024:.1f} MiB (limit {limit / 1024:.1f} MiB)")
        rows.append((n, start_kib, end_kib, peak, grew, samples[0][0], samples[-1][0], rss_slope(samples)))

    print(f"# gaitcast soak: {args.subjects} subjects at {args.rate} Hz, {args.clients} clients at "
          f"{args.client_rate:g} Hz, {args.duration:g} s measured after {args.warmup:g} s ({args.transports}, "
          f"nice {args.nice} (client {args.nice if args.client_nice is None else args.client_nice}), SCHED_FIFO {args.rt_priority or 'off'}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}); logs in {work}\n")
    print("command: " + " ".join(sys.argv) + "\n")
    print("| service | RSS start MiB (t s) | RSS end MiB (t s) | peak MiB | end - start MiB | trend, 2nd half KiB/min |")
    print("|---|---|---|---|---|---|")
    for n, s, e, pk, g, ts, te, slope in rows:
        trend = "n/a" if slope is None else f"{slope:+.1f}"
        print(f"| {n} | {s / 1024:.1f} ({ts:g}) | {e / 1024:.1f} ({te:g}) | {pk / 1024:.1f} | {g / 1024:+.2f} | {trend} |")
    est = r["status"].get("estimator/main", {})
    print()
    print(f"- steps: {r['states_received'] - r['bridged_states']} states received, missed {missed} without a host "
          f"stall ({r['late_unexplained']} later than one period, {r['never_unexplained']} never estimated); in all "
          f"{r['late_steps']} later than one period ({r['late_explained_by_host_stalls']} during host stalls) and "
          f"{r['never_estimated']} never estimated ({r['never_explained_by_host_stalls']} during host stalls); "
          + (f"the latest {r['late_worst_ms']:.1f} ms after its JointState; " if r["late_steps"] else "") +
          f"{r['unlocked_states']} unlocked, {r['bridged_states']} bridged")
    listed = r.get("reinitializations_listed", [])
    if r.get("reinitializations"):
        when = ", ".join(f"{x['t_s']:.1f} s {x['subject']}{' (diverged)' if x['diverged'] else ''}" for x in listed[:12])
        more = f", ... ({len(listed)} listed)" if len(listed) > 12 else ""
        print(f"- re-initializations while measuring: {r['reinitializations']} "
              f"({r['reinitializations_after_divergence']} after a divergence): {when}{more}")
    else:
        print("- re-initializations while measuring: 0")
    print(f"- host stall probe (SCHED_FIFO 99 on {r['stall_probe_realtime_threads']}/{r['stall_probe_cpus']} CPUs): "
          f"{r['host_stalls']} wake-ups more than {r['stall_threshold_ms']:g} ms late, worst "
          f"{r['host_stall_worst_ms']:.1f} ms")
    print(f"- reliable topics: gait_state {r['states_received']} received / {r['states_lost']} lost, gait_events "
          f"{r['events_received']} received / {r['events_lost']} lost, {r['duplicate_or_old']} duplicate or old")
    print(f"- horizon requests: {r['requests_sent']} sent ({r['request_rate_hz']:.0f}/s), {r['replies_ok']} ok, "
          f"{r['replies_stale']} stale, {r['replies_other']} other, {r['request_timeouts']} timeouts; round trip "
          f"p50 {r['rtt_p50_us'] / 1000:.2f} ms, p99 {r['rtt_p99_us'] / 1000:.2f} ms, max {r['rtt_max_us'] / 1000:.2f} ms; "
          f"{r['client_behind_rate']} requests started late")
    print(f"- estimator status: received {est.get('received')}, rejected {est.get('rejected')}, dropped "
          f"{est.get('dropped')}, gaps {est.get('gaps')}, overruns {est.get('overruns')}, {est.get('detail')}")
    print(f"- exits: {exits}")
    print()
    summary = {"result": "FAIL" if failures else "PASS", "failures": failures, "client": r,
               "rss_kib": {n: rss[n] for n in rss},
               "rss_trend_kib_per_min": {row[0]: row[7] for row in rows}, "exits": exits}
    print("SOAK_JSON " + json.dumps(summary))
    if failures:
        print("FAIL: " + "; ".join(failures))
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
