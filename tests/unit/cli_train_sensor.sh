#!/usr/bin/env bash
# gaitcast train --event-sensor (docs/method.md G14): the calibration folds run with the simulated
# foot sensor, the model file says so and model-info shows it; a bad sensor option exits non-zero.
# Usage: cli_train_sensor.sh <path to gaitcast>
set -euo pipefail
G="$1"
W="$(mktemp -d "${TMPDIR:-/tmp}/gaitcast_cli_train_sensor.XXXXXX")"
trap 'rm -rf "$W"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$G" synth --subjects 3 --duration 20 --seed 3 --out "$W/pop" >/dev/null
"$G" train --data "$W/pop" --modes 3 --out "$W/plain.json" >/dev/null 2>&1 || fail "train without sensor"
"$G" train --data "$W/pop" --modes 3 --out "$W/sensed.json" --event-sensor IC,TO --event-sensor-delay-ms 10 \
  --event-sensor-jitter-ms 5 --event-sensor-miss 0.05 >/dev/null 2>"$W/err" || { cat "$W/err" >&2; fail "train with sensor"; }
grep -q "foot sensor IC,TO, delay 10 ms, jitter 5 ms, miss 0.05" "$W/err" || { cat "$W/err" >&2; fail "train does not name the sensor"; }
"$G" model-info "$W/sensed.json" | grep -q "foot sensor in the folds: IC,TO, delay 10 ms" || fail "model-info: no sensor"
"$G" model-info "$W/plain.json" | grep -q "foot sensor in the folds: none" || fail "model-info: sensor where none ran"
"$G" model-info --json "$W/sensed.json" | grep -q '"event_folds": "subject"' || fail "model-info --json: event_folds"
# The sensed folds' IC errors differ from the unsensed ones': so do the IC factors.
ic() { "$G" model-info --json "$1" | python3 -c 'import json,sys; print(json.load(sys.stdin)["calibration"]["event_std_scale"]["IC"])'; }
[ "$(ic "$W/plain.json")" != "$(ic "$W/sensed.json")" ] || fail "IC factor the same with and without the sensor"
rc=0
"$G" train --data "$W/pop" --out "$W/x.json" --event-sensor IC,XX >/dev/null 2>"$W/err" || rc=$?
[ "$rc" != 0 ] || fail "unknown sensed kind accepted"
grep -q "XX" "$W/err" || { cat "$W/err" >&2; fail "error does not name the bad kind"; }
[ ! -e "$W/x.json" ] || fail "model written despite the bad option"
echo "cli_train_sensor: ok"
