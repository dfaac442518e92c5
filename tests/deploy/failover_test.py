#!/usr/bin/env python3
"""Fail-over of estimator and prediction service (docs/method.md G32), run by failover_test.sh
inside the lab PC namespace while the bridge and the STANDBY estimator + prediction service run
in the exoskeleton namespace. Here: the PRIMARY estimator + prediction service (higher
strength) and gaitcast-failover-probe. Steps, each with a deadline:
  1. the standby serves every subject;  2. the primary starts and takes every subject over;
  3. kill -9 of the primary: every subject's gait_state and gait_events come from the standby
     within MAX_GAP_S;  4. the primary restarts and takes over again with a phase jump below
     MAX_JUMP_CYCLES.
Exits 0 on success, 1 with the reason otherwise.

  failover_test.py BIN_DIR MODEL SUBJECTS...
"""
import os
import signal
import statistics
import subprocess
import sys
import threading
import time

MAX_GAP_S = 0.5
MAX_JUMP_CYCLES = 0.03
bin_dir, model, subjects = sys.argv[1], sys.argv[2], sys.argv[3:]
profile = os.environ["GAITCAST_LABPC_PROFILE"]
started = []
lines = []  # (topic, subject, recv_s, joint_seq, phase, writer)
lock = threading.Lock()


def fail(msg):
    print(f"failover: FAIL: {msg}", flush=True)
    sys.exit(1)


def start(args):
    env = dict(os.environ, GAITCAST_DDS_PROFILE=profile)
    p = subprocess.Popen(args, env=env, stdout=subprocess.PIPE if "probe" in args[0] else None,
                         text=True, start_new_session=True)
    started.append(p)
    return p


def primary():
    est = start([f"{bin_dir}/gaitcast-estimator", "--model", model, "--set", "service.instance=primary",
                 "--set", "estimator.ownership_strength=10"])
    pred = start([f"{bin_dir}/gaitcast-prediction", "--model", model, "--set", "service.instance=primary",
                  "--set", "prediction.ownership_strength=10"])
    return est, pred


def read_probe(p):
    for line in p.stdout:
        f = line.split()
        if len(f) == 6:
            with lock:
                lines.append((f[0], f[1], int(f[2]) * 1e-9, int(f[3]), float(f[4]), f[5]))


def wait_for(what, cond, timeout):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        with lock:
            if cond():
                return
        time.sleep(0.02)
    fail(f"timed out after {timeout} s waiting for {what}")


def samples(topic, subject, since=0.0):
    return [l for l in lines if l[0] == topic and l[1] == subject and l[2] >= since]


def writers_since(topic, subject, since):
    return {l[5] for l in samples(topic, subject, since)}


def gap_after(topic, subject, t_kill, dead):
    """Longest receipt gap around the kill: last sample of `dead` to the first of another."""
    s = samples(topic, subject, t_kill - 1.0)
    last_dead = max((l[2] for l in s if l[5] in dead), default=t_kill)
    first_new = min((l[2] for l in s if l[2] > last_dead and l[5] not in dead), default=None)
    return None if first_new is None else first_new - last_dead


def takeover_jump(subject, old, new, topic="state"):
    """Phase of the new owner's first sample against the old owner's last one, advanced by the
    old owner's median phase step per joint_seq: the jump a controller would see."""
    s = samples(topic, subject)
    first_new = next(l for l in s if l[5] == new)
    before = [l for l in s if l[5] == old and l[2] <= first_new[2]]
    if len(before) < 10:
        return None
    steps = [((b[4] - a[4]) % 1.0) / (b[3] - a[3]) for a, b in zip(before[-30:], before[-29:]) if b[3] > a[3]]
    last = before[-1]
    expected = last[4] + statistics.median(steps) * (first_new[3] - last[3])
    return (first_new[4] - expected + 0.5) % 1.0 - 0.5


def duplicates(topic, subject, since):
    seqs = [l[3] for l in samples(topic, subject, since)]
    return len(seqs) - len(set(seqs))


def main():
    probe = start([f"{bin_dir}/gaitcast-failover-probe", "--profile", profile, "--duration", "40"])
    threading.Thread(target=read_probe, args=(probe,), daemon=True).start()
    every = lambda f: lambda: all(f(s) for s in subjects)  # noqa: E731

    # 1. The standby alone serves every subject.
    wait_for("the standby's states and events", every(lambda s: len(samples("state", s)) >= 50 and
                                                       len(samples("events", s)) >= 50), 20)
    with lock:
        standby = {t: set().union(*(writers_since(t, s, 0) for s in subjects)) for t in ("state", "events")}
    print(f"failover: standby writers {standby}", flush=True)

    # 2. The primary starts and takes over once locked (G32 hold).
    est, pred = primary()
    t_start = time.monotonic()
    new_owner = lambda t, s, since, old: any(l[5] not in old for l in samples(t, s, since))  # noqa: E731
    wait_for("the primary to take over", every(lambda s: new_owner("state", s, t_start, standby["state"]) and
                                               new_owner("events", s, t_start, standby["events"])), 20)
    t_owned = time.monotonic()
    wait_for("1 s under the primary", lambda: time.monotonic() >= t_owned + 1.0, 3)
    with lock:
        primary_w = {t: set().union(*(writers_since(t, s, t_owned) for s in subjects)) - standby[t]
                     for t in ("state", "events")}
        for s in subjects:
            for t in ("state", "events"):
                w = writers_since(t, s, t_owned)
                if w & standby[t]:
                    fail(f"{s}: {t} from the standby while the primary owned it (ownership not exclusive?)")
                if duplicates(t, s, t_owned) > 0:
                    fail(f"{s}: {duplicates(t, s, t_owned)} duplicate {t} samples under the primary")
            for t in ("state", "events"):
                jump = takeover_jump(s, next(iter(standby[t])), next(iter(primary_w[t])), t)
                print(f"failover: {s}: {t}: first takeover after start, phase jump {jump:+.4f} cycles", flush=True)
                if jump is None or abs(jump) > MAX_JUMP_CYCLES:
                    fail(f"{s}: {t} phase jump {jump} at the primary's first takeover is above {MAX_JUMP_CYCLES} cycles")

    # 3. kill -9 of the primary (estimator and prediction service at once).
    t_kill = time.monotonic()
    for p in (est, pred):
        os.kill(p.pid, signal.SIGKILL)
        p.wait()
    wait_for("the standby after kill -9", every(lambda s: all(
        gap_after(t, s, t_kill, primary_w[t]) is not None for t in ("state", "events"))), 5)
    worst = 0.0
    for s in subjects:
        for t in ("state", "events"):
            g = gap_after(t, s, t_kill, primary_w[t])
            worst = max(worst, g)
            print(f"failover: {s}: {t} gap after kill -9 of the primary {g:.3f} s", flush=True)
    if worst > MAX_GAP_S:
        fail(f"gap {worst:.3f} s after kill -9 is above {MAX_GAP_S} s")

    # 4. The primary returns and takes over again without a jump.
    t_restart = time.monotonic()
    est, pred = primary()
    old = {t: standby[t] | primary_w[t] for t in ("state", "events")}
    wait_for("the restarted primary to take over", every(lambda s: new_owner("state", s, t_restart, old["state"]) and
                                                         new_owner("events", s, t_restart, old["events"])), 20)
    t_back = time.monotonic()
    wait_for("0.5 s under the restarted primary", lambda: time.monotonic() >= t_back + 0.5, 3)
    with lock:
        for s in subjects:
            for t in ("state", "events"):
                new = next(iter(writers_since(t, s, t_restart) - old[t]))
                jump = takeover_jump(s, next(iter(standby[t])), new, t)
                print(f"failover: {s}: {t}: takeover by the restarted primary {t_back - t_restart:.2f} s after its "
                      f"start, phase jump {jump:+.4f} cycles", flush=True)
                if jump is None or abs(jump) > MAX_JUMP_CYCLES:
                    fail(f"{s}: {t} phase jump {jump} at the takeover is above {MAX_JUMP_CYCLES} cycles")
            dup = duplicates("state", s, t_restart)
            # At most the one joint_seq both wrote while the ownership changed hands.
            if dup > 1:
                fail(f"{s}: {dup} duplicate gait_state samples around the takeover")
            if writers_since("state", s, t_back + 0.1) & standby["state"]:
                fail(f"{s}: the standby's states still delivered after the takeover")
    print("failover: PASS", flush=True)


try:
    main()
finally:
    for p in started:
        if p.poll() is None:
            os.kill(p.pid, signal.SIGINT)
    for p in started:
        try:
            p.wait(timeout=5)
        except subprocess.TimeoutExpired:
            os.kill(p.pid, signal.SIGKILL)
            p.wait()
