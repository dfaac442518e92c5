#!/usr/bin/env bash
# `gaitcast record` end to end on loopback: a stand-in encoder-bridge (gaitcast-dds-probe)
# publishes joint_state for two subjects, with every 50th sample lost; the recorder keeps one
# subject, is stopped with SIGINT, and must have written a trial in the training format whose
# angles are the published ones (degrees, uniform time), the events given by --events, a
# .recording.json note and a summary with the counts. Then: no publisher -> exit 1.
#
#   record_test.sh GAITCAST PROBE OUT_DIR
# With the real encoder-bridge (record_services.sh): GAITCAST_RECORD_PUBLISHER is a command
# publishing subject rec1 (and other subjects) on $GAITCAST_DDS_DOMAIN and ending by itself,
# GAITCAST_RECORD_SOURCE the trial file it replays once at 100 Hz. The angles are then checked
# against that file (after finding the recording's start in it), the foot-switch events are
# placed on the monotonic clock around the recording, and no sample may be lost.
set -euo pipefail

gaitcast="$1"
# shellcheck disable=SC2034  # $2, the probe: the deploy tests share one argument list
probe="$2"
source_file="${GAITCAST_RECORD_SOURCE:-}"
out="$3/record-test${source_file:+-services}"
export GAITCAST_DDS_DOMAIN="${GAITCAST_DDS_DOMAIN:-176}"
rm -rf "$out"
mkdir -p "$out"
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
}
trap cleanup EXIT

# Foot-switch log on the source's monotonic clock: the probe stamps sample k at 1000 s + (k-1)/100.
if [ -z "$source_file" ]; then
cat >"$out/footswitch.csv" <<EOF
time_s,side,event
1000.2,L,IC
1000.7,R,IC
1001.2,L,IC
1001.7,R,IC
1002.2,L,IC
1002.7,R,IC
1005.0,L,IC
EOF
else
  # The real bridge stamps with CLOCK_MONOTONIC from now on (python's time.monotonic() is the
  # same clock): events every 0.5 s from 2 s to 4.5 s, and one long after the end.
  python3 -c '
import time
t = time.monotonic()
print("time_s,side,event")
for k in range(6):
    print("%.6f,%s,IC" % (t + 2.0 + 0.5 * k, "LR"[k % 2]))
print("%.6f,L,IC" % (t + 600))' >"$out/footswitch.csv"
fi

"$gaitcast" record --subject rec1 --out "$out/trials" --events "$out/footswitch.csv" \
  >"$out/record.out" 2>"$out/record.err" &
rec=$!
pids+=("$rec")

publisher="${GAITCAST_RECORD_PUBLISHER:-'$probe' pub --topic joint_state --subject rec1 --count 300 --rate 100 --drop-every 50 --t0-ns 1000000000000 --linger 0.5 &
'$probe' pub --topic joint_state --subject other1 --count 300 --rate 100 --t0-ns 1000000000000 --linger 0.5 &
wait}"
bash -c "$publisher" >"$out/pub.log" 2>&1 || { echo "FAIL: publisher"; cat "$out/pub.log"; exit 1; }
sleep 0.5
kill -INT "$rec"
rc=0
wait "$rec" || rc=$?
pids=()
cat "$out/record.err" >&2
cat "$out/record.out"
[ $rc -eq 0 ] || { echo "FAIL: gaitcast record exited $rc"; exit 1; }

if [ -n "$source_file" ]; then
# The real bridge: it replays the 100 Hz source at 100 Hz; tick k publishes, stamped one filter
# delay earlier, the source's angle linearly interpolated to that instant (joint_pipeline.cpp).
# So each recorded trial is the source from an unknown start: find it (1 ms grid, then
# 0.01 ms), then every angle must match, except rows the recorder interpolated over a gap.
# Under heavy CPU load the bridge skips late ticks (its log counts them): those, and only
# those, may be missing; longer gaps split the recording into trials, each checked alone.
late=$(sed -n 's/.*published [0-9]* samples (\([0-9]*\) late.*/\1/p' "$out/pub.log" | tail -n 1)
python3 - "$out" "$source_file" "${late:-0}" <<'EOF'
import csv, glob, json, math, os, sys
out, source, late = sys.argv[1], sys.argv[2], int(sys.argv[3])
summary = dict(kv.split("=", 1) for kv in open(f"{out}/record.out").read().split()[1:])
def check(cond, msg):
    if not cond:
        print("FAIL:", msg); sys.exit(1)
check(summary["subject"] == "rec1", summary)
check(int(summary["seq_missing"]) <= late, f"{summary['seq_missing']} samples missing, the bridge skipped {late}: {summary}")
check(int(summary["dropped_invalid"]) == 0 and int(summary["dropped_not_increasing"]) == 0, summary)
check(int(summary["trials"]) == 1 + int(summary["splits"]), summary)
check(not glob.glob(f"{out}/trials/other1*"), "the other subject was recorded")
src = [[float(x) for x in r] for r in list(csv.reader(open(source)))[1:]]
sdt = src[1][0] - src[0][0]
def at(t, c):
    pos = t / sdt
    i = int(math.floor(pos))
    if i < 0 or i + 1 >= len(src):
        return None
    f = pos - i
    return (1 - f) * src[i][1 + c] + f * src[i + 1][1 + c]
def row_err(shift, r):
    worst = 0.0
    for c in range(6):
        v = at(shift + r[0], c)
        if v is None:
            return float("inf")
        worst = max(worst, abs(r[1 + c] - v))
    return worst
def err(shift, rows):
    # Median, not max: rows interpolated over a gap must not pull the shift off the samples.
    e = sorted(row_err(shift, r) for r in rows)
    return e[len(e) // 2]
angles = sorted(t for t in glob.glob(f"{out}/trials/rec1_rec*.csv") if not t.endswith("_events.csv"))
check(len(angles) == int(summary["trials"]), f"files: {angles}")
fs = [(float(r[0]), r[1]) for r in list(csv.reader(open(f"{out}/footswitch.csv")))[1:]]
rows_total = bad_total = events_total = 0
worst_all = 0.0
for path in angles:
    stem = path[:-4]
    note = json.load(open(stem + ".recording.json"))
    rows = list(csv.reader(open(path)))
    check(rows[0] == ["time_s", "hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r"], rows[0])
    data = [[float(x) for x in r] for r in rows[1:]]
    dt = [b[0] - a[0] for a, b in zip(data, data[1:])]
    check(max(abs(d - 0.01) for d in dt) < 1e-6, "time is not uniform at 100 Hz")
    # time_s counts from the session's first sample in every trial (a later trial starts
    # later), so the source start is the same small shift for all of them.
    probe_rows = data[::5]
    best = min((err(k * 1e-3, probe_rows), k * 1e-3) for k in range(0, 1000))
    best = min((err(best[1] + k * 1e-5, probe_rows), best[1] + k * 1e-5) for k in range(-100, 101))
    errs = [row_err(best[1], r) for r in data]
    bad = [e for e in errs if e >= 0.01]
    check(max(errs) < 2.0, f"{path}: angles differ from the source by up to {max(errs):.3f} deg")
    rows_total += len(data); bad_total += len(bad)
    worst_all = max([worst_all] + [e for e in errs if e < 0.01])
    span = (data[0][0], data[-1][0])
    t0 = note["t0_stamp_ns"] / 1e9
    inside = [(t - t0, s) for t, s in fs if span[0] <= t - t0 <= span[1]]
    events = list(csv.reader(open(stem + "_events.csv")))[1:] if os.path.exists(stem + "_events.csv") else []
    check(len(events) == len(inside), f"{path}: events {events} vs footswitch inside {inside}")
    for (t, s), r in zip(inside, events):
        check(abs(float(r[0]) - t) < 1e-4 and r[1] == s and r[2] == "IC", f"event {r} != {t, s}")
    events_total += len(events)
check(rows_total == int(summary["rows_written"]), f"{rows_total} rows vs {summary}")
check(bad_total <= int(summary["interpolated"]), f"{bad_total} rows differ from the source, only {summary['interpolated']} interpolated")
check(rows_total >= 300 and events_total >= 2, f"{rows_total} rows, {events_total} events")
print(f"record check (real encoder-bridge): {len(angles)} trial(s), {rows_total} rows equal to the source "
      f"(max {worst_all:.6f} deg) except {bad_total} interpolated over gaps; bridge skipped {late} ticks; "
      f"{events_total} events on the trials' axes; summary {summary}")
EOF
else
python3 - "$out" <<'EOF'
import csv, glob, json, math, os, sys
out = sys.argv[1]
summary = dict(kv.split("=", 1) for kv in open(f"{out}/record.out").read().split()[1:])
def check(cond, msg):
    if not cond:
        print("FAIL:", msg); sys.exit(1)
check(summary["subject"] == "rec1", summary)
check(summary["trials"] == "1", f"expected one trial: {summary}")
check(int(summary["seq_missing"]) >= 5, f"the 5 lost samples must be counted: {summary}")
check(int(summary["dropped_invalid"]) == 0 and int(summary["dropped_not_increasing"]) == 0, summary)
trials = sorted(glob.glob(f"{out}/trials/*.csv"))
angles = [t for t in trials if not t.endswith("_events.csv")]
check(len(angles) == 1 and os.path.basename(angles[0]).startswith("rec1_rec"), f"files: {trials}")
stem = angles[0][:-4]
check(not glob.glob(f"{out}/trials/other1*"), "the other subject was recorded")
note = json.load(open(stem + ".recording.json"))
rows = list(csv.reader(open(angles[0])))
check(rows[0] == ["time_s", "hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r"], rows[0])
data = [[float(x) for x in r] for r in rows[1:]]
check(len(data) == int(summary["rows_written"]) and len(data) >= 280, f"{len(data)} rows")
dt = [b[0] - a[0] for a, b in zip(data, data[1:])]
check(max(abs(d - 0.01) for d in dt) < 1e-6, "time is not uniform at 100 Hz")
# tests/deploy/standin_samples.hpp
amp = [0.4, 0.6, 0.25, 0.4, 0.6, 0.25]
pha = [0.0, 1.0, 2.0, math.pi, math.pi + 1.0, math.pi + 2.0]
off = [0.1, 0.3, 0.0, 0.1, 0.3, 0.0]
shift = (note["t0_stamp_ns"] - 1_000_000_000_000) / 1e9
worst = 0.0
for r in data:
    t = shift + r[0]
    for c in range(6):
        expect = math.degrees(off[c] + amp[c] * math.sin(2 * math.pi * t + pha[c]))
        worst = max(worst, abs(r[1 + c] - expect))
check(worst < 0.1, f"angles differ from the published ones by up to {worst:.4f} deg")
events = list(csv.reader(open(stem + "_events.csv")))
check(events[0] == ["time_s", "side", "event"] and len(events) == 7,
      f"expected the 6 footswitch events inside the trial: {events}")
check(note["events"] == 6 and note["t0_stamp_ns"] >= 1_000_000_000_000, note)
print(f"record check: {len(data)} rows, max angle error {worst:.5f} deg, 6 events, summary {summary}")
EOF
fi

# Nothing published: a clear failure, not an empty trial.
rc=0
"$gaitcast" record --subject nobody --out "$out/empty" --duration 1.5 >"$out/empty.out" 2>"$out/empty.err" || rc=$?
[ $rc -eq 1 ] && grep -q "nothing recorded" "$out/empty.err" \
  || { echo "FAIL: recording nothing should exit 1 with a message (rc $rc)"; cat "$out/empty.err"; exit 1; }
echo "PASS: gaitcast record"
