#!/usr/bin/env python3
"""A lossy and interrupted exoskeleton <-> lab PC link (issue 13 item 4; docs/reliability.md
"Lossy and interrupted link").

The real services in two network namespaces joined by a veth pair (deploy/netns-two-hosts),
with the exo-labpc profile: encoder-bridge + estimator + an observer (gaitcast-link-probe
--states) in "exo", the prediction service + a controller (gaitcast-link-probe --events
--client) in "labpc". This script, run again inside "labpc" (--drive), drops packets on the
veth with nftables on input at both ends (`numgen random mod 100 < N drop`), in phases:
clean, 5 % loss, 20 % loss, clean, a 2 s partition (every packet dropped), recovery, a 2 s
stalled transmitter on the exo end (tc tbf at 10 kB/s holding every packet) and its recovery
(not run with --no-stall, or when net.core.wmem_max is below the profile's send buffer: G35);
then judges
the probes' logs against the bounds below and writes OUT/summary.json.

    sudo tests/reliability/lossy_link.py --bin build/bin --model MODEL [--out DIR] [--json FILE]
Exit 0 all bounds held, 1 one did not (or the run failed), 77 skipped (no root, no network
namespaces or no nft).
"""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
EXO_IP, LABPC_IP = "10.77.0.1", "10.77.0.2"
# Each end drops what it receives (input hook): a dropped packet vanishes like one lost on the
# air, while an output-hook drop would fail the sender's sendto() with EPERM.
VETH = {"labpc": "veth-labpc", "exo": "veth-exo"}  # the pair's ends (deploy/netns-two-hosts)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "python"))
import lossy_link_judge as judge  # noqa: E402  (the analysis and the bounds)
from gaitcast_loopback import rss_kib  # noqa: E402


def outer(args):
    if os.geteuid() != 0:
        print("SKIP: needs root for network namespaces and nftables")
        return 77
    if not shutil.which("nft"):
        print("SKIP: nft (Debian package nftables, deploy/install-deps) not found")
        return 77
    out = os.path.abspath(args.out or tempfile.mkdtemp(prefix="gaitcast-lossy-"))
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    bin_dir = os.path.abspath(args.bin)
    model = os.path.abspath(args.model)
    if not os.path.isfile(model):
        print(f"FAIL: model {model} missing")
        return 1
    if args.stall and wmem_max() < STALL_SEND_BUFFER:
        # G35: with a capped send buffer the stall fills the estimator's socket and its same-host
        # peers lose it (docs/reliability.md); that is the host's setting, not the services'.
        print(f"NOTE: stall phase not run: net.core.wmem_max {wmem_max()} < {STALL_SEND_BUFFER} "
              "(deploy/profiles/exo-labpc.sysctl.conf)")
        args.stall = False
    profile = os.path.join(out, "profile.xml")
    subprocess.run([os.path.join(ROOT, "deploy/profiles/render"), os.path.join(ROOT, "deploy/profiles/exo-labpc.xml"),
                    "-o", profile, "-s", f"GAITCAST_EXO_IP={EXO_IP}", "-s", f"GAITCAST_LABPC_IP={LABPC_IP}"], check=True)
    env = dict(os.environ, FASTRTPS_DEFAULT_PROFILES_FILE=profile, GAITCAST_DDS_DOMAIN=str(args.domain))
    cfg = os.path.join(ROOT, "deploy/config")
    probe = os.path.join(bin_dir, "gaitcast-link-probe")
    # `echo $$ > F; exec P`: the service keeps the shell's pid, which --drive reads for RSS.
    exo_env = "GAITCAST_DDS_PROFILE=gaitcast_exo"
    name = f"gcl{os.getpid() % 100000}"
    cmd = [os.path.join(ROOT, "deploy/netns-two-hosts"), "--name", name,
           "--exo-ip", EXO_IP, "--labpc-ip", LABPC_IP, "--log-dir", os.path.join(out, "logs"),
           "--timeout", str(int(args.timeout)), "--settle", "0.5",
           "--exo-bg", f"echo $$ > '{out}/estimator.pid'; {exo_env} exec '{bin_dir}/gaitcast-estimator' "
                       f"-c '{cfg}/exo/estimator.json' --model '{model}'",
           "--exo-bg", f"echo $$ > '{out}/bridge.pid'; {exo_env} exec '{bin_dir}/gaitcast-encoder-bridge' "
                       f"-c '{cfg}/exo/encoder-bridge.json'",
           "--exo-bg", f"exec '{probe}' --domain {args.domain} --profile gaitcast_exo --states --statuses --out '{out}/exo.jsonl' "
                       f"--duration {args.timeout}",
           "--labpc-bg", f"echo $$ > '{out}/prediction.pid'; GAITCAST_DDS_PROFILE=gaitcast_labpc exec "
                         f"'{bin_dir}/gaitcast-prediction' -c '{cfg}/labpc/prediction.json' --model '{model}'"
                         + "".join(f" --set '{s}'" for s in args.prediction_set),
           "--labpc", f"exec '{sys.executable}' '{os.path.abspath(__file__)}' --drive --out '{out}' --probe '{probe}' "
                      f"--exo-ns {name}-exo "
                      f"--domain {args.domain} --loss-s {args.loss_s}" + ("" if args.stall else " --no-stall")]
    rc = subprocess.run(cmd, env=env).returncode
    if rc == 77:
        print("SKIP: network namespaces unavailable")
        return 77
    summary = os.path.join(out, "summary.json")
    if os.path.exists(summary):
        with open(summary) as f:
            s = json.load(f)
        print(judge.table(s))
        for v in s["violations"]:
            print("FAIL:", v)
        if args.json:
            shutil.copy(summary, args.json)
    if rc != 0:
        print(f"FAIL: the two-host run failed (exit {rc}; logs in {out}/logs)")
        return 1
    print(f"PASS: lossy and interrupted link within bounds (logs in {out})")
    return 0


STALL_SEND_BUFFER = 4194304  # deploy/profiles/exo-labpc.xml's sendBufferSize (G35)


def wmem_max():
    try:
        with open("/proc/sys/net/core/wmem_max") as f:
            return int(f.read())
    except (OSError, ValueError):
        return 0


def nft(script, exo_ns):
    """Runs an nft script in this (labpc) namespace and in the exo one."""
    for side, prefix in (("labpc", []), ("exo", ["ip", "netns", "exec", exo_ns])):
        subprocess.run(prefix + ["nft", "-f", "-"], input=script.replace("VETH", VETH[side]), text=True, check=True)


def set_link(mode, exo_ns):
    """mode: None (clean), an int N (N % random loss each way), "partition" or "stall"."""
    # A stalled transmitter (a Wi-Fi driver retrying, a full radio queue): the exo end's queue
    # drains at 10 kB/s and holds what it cannot send, so the senders' socket buffers fill up.
    exo = ["ip", "netns", "exec", exo_ns, "tc", "qdisc"]
    if mode == "stall":
        subprocess.run(exo + ["replace", "dev", VETH["exo"], "root", "tbf", "rate", "80kbit", "burst", "1600",
                              "limit", "10000000"], check=True)
    else:
        subprocess.run(exo + ["del", "dev", VETH["exo"], "root"], capture_output=True)  # none yet: fine
    rules = "flush chain inet gcloss in\n"
    rules += 'add rule inet gcloss in iifname "VETH" counter\n'  # every packet: the denominator
    if mode == "partition":
        rules += 'add rule inet gcloss in iifname "VETH" counter drop\n'
    elif isinstance(mode, int):
        rules += f'add rule inet gcloss in iifname "VETH" numgen random mod 100 < {mode} counter drop\n'
    nft(rules, exo_ns)


def link_counters(exo_ns):
    """(packets received, packets dropped) on the veth since the last set_link, both ends."""
    seen = dropped = 0
    for prefix in ([], ["ip", "netns", "exec", exo_ns]):
        j = json.loads(subprocess.run(prefix + ["nft", "-j", "list", "table", "inet", "gcloss"], capture_output=True,
                                      text=True, check=True).stdout)
        for item in j["nftables"]:
            rule = item.get("rule")
            if not rule:
                continue
            counter = next((e["counter"]["packets"] for e in rule["expr"] if "counter" in e), 0)
            if any("drop" in e for e in rule["expr"]):
                dropped += counter
            else:
                seen += counter
    return seen, dropped



def drive(args):
    out = args.out
    exo_ns = args.exo_ns
    nft("add table inet gcloss\nadd chain inet gcloss in { type filter hook input priority 0; }\n", exo_ns)
    set_link(None, exo_ns)
    pids = {}
    for name in ("estimator", "bridge", "prediction"):
        with open(os.path.join(out, f"{name}.pid")) as f:
            pids[name] = int(f.read())
    probe = subprocess.Popen([args.probe, "--domain", str(args.domain), "--profile", "gaitcast_labpc", "--events",
                              "--client", "--out", os.path.join(out, "labpc.jsonl"), "--duration", "300"])
    logs = judge.Logs(os.path.join(out, "exo.jsonl"), os.path.join(out, "labpc.jsonl"))
    phases, rss = [], []
    try:
        # Ready: the controller has seen fresh locked events for 0.5 s in a row.
        deadline = time.monotonic() + 40
        while not logs.controller_ok_for(0.5):
            if time.monotonic() > deadline or probe.poll() is not None:
                print("lossy_link: the controller never got fresh locked events", file=sys.stderr)
                return 1
            time.sleep(0.05)
        plan = [("clean", None, 2.0), ("loss 5 %", 5, args.loss_s), ("loss 20 %", 20, args.loss_s),
                ("clean again", None, 2.0), ("partition", "partition", 2.0), ("recovery", None, 3.0)]
        if args.stall:
            plan += [("stalled link", "stall", 2.0), ("recovery after stall", None, 3.0)]
        for name, mode, seconds in plan:
            set_link(mode, exo_ns)
            start = time.monotonic_ns()
            end = start + int(seconds * 1e9)
            while time.monotonic_ns() < end:
                rss.append({"t": time.monotonic_ns(), **{k: rss_kib(p) for k, p in pids.items()}})
                time.sleep(0.1)
            seen, dropped = link_counters(exo_ns)
            phases.append({"name": name, "mode": mode, "start": start, "end": time.monotonic_ns(),
                           "packets": seen, "dropped": dropped})
        set_link(None, exo_ns)
    finally:
        probe.send_signal(signal.SIGINT)
        try:
            probe.wait(timeout=10)
        except subprocess.TimeoutExpired:
            probe.kill()
            probe.wait()
    logs.read()
    summary = judge.judge(logs, phases, rss)
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    return 1 if summary["violations"] else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"), help="folder of the gaitcast programs")
    ap.add_argument("--model", help="gait model (e.g. build/tests/deploy/services/model.json)")
    ap.add_argument("--out", help="logs and summary.json (default: a temporary folder)")
    ap.add_argument("--domain", type=int, default=176)
    ap.add_argument("--loss-s", type=float, default=6.0, help="seconds of each loss phase")
    ap.add_argument("--timeout", type=float, default=90)
    ap.add_argument("--json", help="copy summary.json here")
    ap.add_argument("--no-stall", dest="stall", action="store_false",
                    help="leave out the stalled-transmitter phase (G35)")
    ap.add_argument("--prediction-set", action="append", default=[], help="--set for the prediction service")
    ap.add_argument("--drive", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--probe", help=argparse.SUPPRESS)
    ap.add_argument("--exo-ns", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.drive:
        return drive(args)
    if not args.model:
        ap.error("--model is required")
    return outer(args)


if __name__ == "__main__":
    sys.exit(main())
