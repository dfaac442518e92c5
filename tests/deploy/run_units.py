#!/usr/bin/env python3
"""Starts installed systemd units the way systemd would, on a host without systemd as PID 1
(this container): for ctest deploy_package_systemd (package_systemd_test.sh).

  run_units.py --conditions UNIT...     prints "UNIT run" or "UNIT skipped: <condition>" per unit
  run_units.py --run READY_FILE UNIT... starts every unit whose conditions hold, writes
                                        "UNIT PID" lines to READY_FILE, then supervises them until
                                        SIGTERM/SIGINT: stops each with its KillSignal and waits
                                        TimeoutStopSec. Exit 0 only if none exited on its own and
                                        every one stopped cleanly.

Taken from each unit file (/etc/systemd/system, then /usr/lib/systemd/system): EnvironmentFile
(a leading "-": optional), Environment, UnsetEnvironment, ConditionPathExists, ExecStartPre (a
leading "-": failure ignored), ExecStart with ${VAR} (one word) and $VAR (split on blanks),
User/Group (setpriv), Nice, CPUSchedulingPolicy (other, batch, idle), KillSignal, TimeoutStopSec,
and CPUWeight: systemd makes each unit a cgroup with that weight; here each unit is its own
session (as under systemd) and its autogroup gets the nice value of the same kernel weight
(weight 100 = nice 0, each nice step a factor 1.25). The sandboxing options are not applied
here: systemd-analyze verify checks them.
"""
import math
import os
import shlex
import signal
import subprocess
import sys
import time

UNIT_DIRS = ("/etc/systemd/system", "/usr/lib/systemd/system")
MULTI = {"EnvironmentFile", "Environment", "UnsetEnvironment", "ConditionPathExists", "ExecStartPre"}


def parse_unit(name):
    for d in UNIT_DIRS:
        path = os.path.join(d, name)
        if os.path.isfile(path):
            break
    else:
        sys.exit(f"FAIL: unit {name} not found in {', '.join(UNIT_DIRS)}")
    keys = {}
    for raw in open(path):
        line = raw.strip()
        if not line or line[0] in "#;" or line.startswith("["):
            continue
        k, _, v = line.partition("=")
        if k in MULTI:
            keys.setdefault(k, []).append(v)
        else:
            keys[k] = v
    keys["_path"] = path
    return keys


def read_env_file(path):
    env = {}
    for raw in open(path):
        line = raw.strip()
        if not line or line[0] in "#;":
            continue
        k, sep, v = line.partition("=")
        if not sep:
            continue
        v = v.strip()
        if len(v) >= 2 and v[0] == v[-1] and v[0] in "'\"":
            v = v[1:-1]
        env[k.strip()] = v
    return env


def unit_env(u):
    """systemd's service environment: its own basics, then Environment=, then the files in order."""
    env = {"PATH": "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin", "LANG": "C.UTF-8"}
    if "User" in u:
        env.update({"USER": u["User"], "LOGNAME": u["User"]})
    for assignment in u.get("Environment", []):
        for word in shlex.split(assignment):
            k, _, v = word.partition("=")
            env[k] = v
    for spec in u.get("EnvironmentFile", []):
        optional = spec.startswith("-")
        path = spec[1:] if optional else spec
        if not os.path.isfile(path):
            if optional:
                continue
            raise RuntimeError(f"{u['_path']}: EnvironmentFile {path} is missing (systemd would fail the unit)")
        env.update(read_env_file(path))
    for names in u.get("UnsetEnvironment", []):
        for n in names.split():
            env.pop(n, None)
    return env


def command_line(cmd, env):
    """Splits an Exec line and expands ${VAR} (in place, one word) and $VAR (a whole word, split)."""
    words = []
    for w in shlex.split(cmd):
        if w.startswith("$") and not w.startswith("${"):
            words += env.get(w[1:], "").split()
            continue
        while "${" in w:
            a = w.index("${")
            b = w.index("}", a)
            w = w[:a] + env.get(w[a + 2:b], "") + w[b + 1:]
        words.append(w)
    return words


def skipped_by(u):
    for cond in u.get("ConditionPathExists", []):
        negate = cond.startswith("!")
        path = cond[1:] if negate else cond
        if os.path.exists(path) == negate:
            return "ConditionPathExists=" + cond
    return None


def as_user(u, argv):
    if "User" not in u:
        return argv
    return ["setpriv", "--reuid", u["User"], "--regid", u.get("Group", u["User"]), "--init-groups"] + argv


POLICIES = {"other": os.SCHED_OTHER, "batch": os.SCHED_BATCH, "idle": os.SCHED_IDLE}


def autogroup_nice(u):
    """The autogroup nice standing in for the unit's CPUWeight= (None: not set)."""
    if "CPUWeight" not in u:
        return None
    weight = int(u["CPUWeight"])
    if not 1 <= weight <= 10000:
        raise RuntimeError(f"{u['_path']}: CPUWeight={weight} is outside 1-10000")
    return max(-20, min(19, round(-math.log(weight / 100) / math.log(1.25))))


def priority(u):
    """A preexec function applying the unit's session, CPUWeight=, Nice= and CPUSchedulingPolicy=."""
    nice = int(u.get("Nice", "0"))
    policy = u.get("CPUSchedulingPolicy", "other")
    if policy not in POLICIES:
        raise RuntimeError(f"{u['_path']}: CPUSchedulingPolicy={policy} is not emulated here")
    group_nice = autogroup_nice(u)

    def apply():
        os.setsid()
        if group_nice is not None and os.path.exists("/proc/self/autogroup"):
            with open("/proc/self/autogroup", "w") as f:
                f.write(str(group_nice))
        os.nice(nice)
        os.sched_setscheduler(0, POLICIES[policy], os.sched_param(0))
    return apply


def start(name, u, log_dir):
    env = unit_env(u)
    prio = priority(u)
    log = open(os.path.join(log_dir, name + ".log"), "w")
    for pre in u.get("ExecStartPre", []):
        ignore = pre.startswith("-")
        argv = command_line(pre[1:] if ignore else pre, env)
        rc = subprocess.call(as_user(u, argv), env=env, stdout=log, stderr=subprocess.STDOUT, preexec_fn=prio)
        if rc != 0 and not ignore:
            raise RuntimeError(f"{name}: ExecStartPre {argv} exited {rc}")
    argv = command_line(u["ExecStart"], env)
    if not os.access(argv[0], os.X_OK):
        raise RuntimeError(f"{name}: ExecStart {argv[0]} is not an executable (systemd: status 203/EXEC)")
    log.write("ExecStart: " + " ".join(argv) + "\n")
    log.flush()
    return subprocess.Popen(as_user(u, argv), env=env, stdout=log, stderr=subprocess.STDOUT, preexec_fn=prio)


def main():
    mode, args = sys.argv[1], sys.argv[2:]
    if mode == "--conditions":
        for name in args:
            why = skipped_by(parse_unit(name))
            print(f"{name} " + (f"skipped: {why}" if why else "run"))
        return 0
    ready, names = args[0], args[1:]
    log_dir = os.path.dirname(os.path.abspath(ready))
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    units = {n: parse_unit(n) for n in names}
    procs = {}
    try:
        for n, u in units.items():
            why = skipped_by(u)
            if why:
                print(f"{n}: skipped ({why})", flush=True)
                continue
            procs[n] = start(n, u, log_dir)
        with open(ready + ".tmp", "w") as f:
            f.writelines(f"{n} {p.pid}\n" for n, p in procs.items())
        os.rename(ready + ".tmp", ready)
        died = []
        while not stop and not died:
            died = [n for n, p in procs.items() if p.poll() is not None]
            time.sleep(0.1)
        for n in died:
            print(f"FAIL: {n} exited on its own with {procs[n].returncode} (log: {log_dir}/{n}.log)", flush=True)
        clean = not died
        for n, p in procs.items():
            if p.poll() is None:
                p.send_signal(getattr(signal, units[n].get("KillSignal", "SIGTERM")))
        for n, p in procs.items():
            try:
                rc = p.wait(timeout=float(units[n].get("TimeoutStopSec", "90")))
            except subprocess.TimeoutExpired:
                p.kill()
                rc = "killed after TimeoutStopSec"
            if n not in died and rc != 0:
                print(f"FAIL: {n} stopped with {rc} (log: {log_dir}/{n}.log)", flush=True)
                clean = False
        return 0 if clean else 1
    except BaseException:
        for p in procs.values():
            if p.poll() is None:
                p.kill()
        raise


if __name__ == "__main__":
    sys.exit(main())
