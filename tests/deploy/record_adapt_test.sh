#!/usr/bin/env bash
# `gaitcast record` output goes straight into `gaitcast adapt` (docs/method.md G40): the real
# encoder-bridge replays a 15 s synthetic walk once (loopback, domain 181); `record` without
# --events writes the trial and its .recording.json note, adapt refuses it (exit 2: no events);
# then the walk's events are added as the note says (time axis found by matching the recorded
# angles against the source), and adapt must give the same event means as from the source walk.
#
#   record_adapt_test.sh GAITCAST BIN_DIR OUT_DIR
set -euo pipefail
gaitcast="$1"; bin="$2"; out="$3/record-adapt"
rm -rf "$out"; mkdir -p "$out/src" "$out/rec" "$out/pop"
unset GAITCAST_DDS_PROFILE FASTRTPS_DEFAULT_PROFILES_FILE
export GAITCAST_DDS_DOMAIN=181 GAITCAST_DDS_TRANSPORTS=udp
pids=()
cleanup() { local p; for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$gaitcast" synth --subjects 4 --duration 30 --seed 1 --out "$out/pop" >/dev/null
"$gaitcast" train --data "$out/pop" --modes 4 --calibration-folds 0 --out "$out/generic.json" >/dev/null 2>&1
"$gaitcast" synth --subjects 1 --duration 15 --seed 9 --out "$out/src" >/dev/null

"$gaitcast" record --subject rec1 --out "$out/rec" --duration 60 >"$out/record.out" 2>"$out/record.err" &
rec=$!; pids+=("$rec")
"$bin/gaitcast-encoder-bridge" --rate 100 --replay "$out/src/synth01_walk.csv" --set replay.subject_ids=rec1 \
  --set synthetic.subjects=0 --set bridge.loop=false --set bridge.wait_for_readers=1 \
  --set bridge.wait_timeout_s=10 >"$out/bridge.out" 2>"$out/bridge.err" || fail "bridge: $(tail -3 "$out/bridge.err")"
kill -INT "$rec"
wait "$rec" || fail "record exited $?: $(cat "$out/record.err")"
pids=()
trial="$(ls "$out/rec/"*.csv | head -1)"
[ -n "$trial" ] && [ -e "${trial%.csv}.recording.json" ] || fail "record wrote no trial with its note"

rc=0
"$gaitcast" adapt --model "$out/generic.json" --data "$out/rec" --out "$out/x.json" 2>"$out/adapt0.err" || rc=$?
[ "$rc" = 2 ] || fail "adapt without events: exit $rc, expected 2"
grep -q "events file not found" "$out/adapt0.err" || fail "adapt without events: $(cat "$out/adapt0.err")"
grep -q "without --events writes none" "$out/adapt0.err" || fail "adapt without events gives no hint"

# Every recorded trial (a late sample splits the recording) gets the source's events on its axis.
python3 - "$out/src/synth01_walk.csv" "$out/rec" <<'PY'
import csv, glob, sys
src = [[float(x) for x in r] for r in list(csv.reader(open(sys.argv[1])))[1:]]
events = list(csv.reader(open(sys.argv[1][:-4] + "_events.csv")))[1:]
for path in sorted(glob.glob(sys.argv[2] + "/*.csv")):
    if path.endswith("_events.csv"): continue
    rec = [[float(x) for x in r] for r in list(csv.reader(open(path)))[1:]]
    # The source row whose next 60 rows match the trial's first ones: where its first row was.
    err, k = min((sum((src[k + i][c] - rec[i][c]) ** 2 for i in range(0, 60, 3) for c in range(1, 7)), k)
                 for k in range(len(src) - 60))
    if err > 50: sys.exit("%s: no match of the recorded angles in the source (sse %.1f)" % (path, err))
    shift = rec[0][0] - src[k][0]
    with open(path[:-4] + "_events.csv", "w") as f:
        f.write("time_s,side,event\n")
        for t, side, ev in events:
            if rec[0][0] <= float(t) + shift <= rec[-1][0]: f.write("%.6f,%s,%s\n" % (float(t) + shift, side, ev))
PY

"$gaitcast" adapt --model "$out/generic.json" --data "$out/rec" --out "$out/rec.json" >"$out/adapt.out" 2>&1 ||
  fail "adapt on the record folder: $(cat "$out/adapt.out")"
"$gaitcast" adapt --model "$out/generic.json" --data "$out/src" --out "$out/src.json" >/dev/null 2>&1
"$gaitcast" model-info --json "$out/rec.json" >"$out/rec.info"
"$gaitcast" model-info --json "$out/src.json" >"$out/src.info"
python3 - "$out/rec.info" "$out/src.info" <<'PY'
import json, sys
r, s = (json.load(open(p)) for p in sys.argv[1:3])
assert r["provenance"]["adapted_from"]["strides"] >= 18 and r["provenance"]["files_rejected"] == 0, r["provenance"]
for ev in ("FF", "HO", "TO"):
    d = abs(r["mean_event_timing"][ev] - s["mean_event_timing"][ev])
    print("%s: record %.4f, source %.4f" % (ev, r["mean_event_timing"][ev], s["mean_event_timing"][ev]))
    assert d < 0.005, ev
PY
echo "record_adapt: passed"
