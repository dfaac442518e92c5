#!/usr/bin/env bash
# gaitcast adapt end to end on synthetic subjects: success writes a model whose model-info names
# the generic model's sha256; each kind of bad input exits 2 with its reason (docs/method.md G41).
# Usage: cli_adapt.sh <path to gaitcast>
set -euo pipefail
G="$1"
W="$(mktemp -d "${TMPDIR:-/tmp}/gaitcast_cli_adapt.XXXXXX")"
trap 'rm -rf "$W"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# expect_exit <code> <text in stderr> <command...>
expect_exit() {
  local want="$1" text="$2"; shift 2
  local rc=0
  "$@" >"$W/out" 2>"$W/err" || rc=$?
  [ "$rc" = "$want" ] || { cat "$W/err" >&2; fail "exit $rc, expected $want: $*"; }
  grep -q -- "$text" "$W/err" || { cat "$W/err" >&2; fail "stderr lacks '$text': $*"; }
}

"$G" synth --subjects 4 --duration 30 --seed 1 --out "$W/pop" >/dev/null
"$G" train --data "$W/pop" --modes 4 --out "$W/generic.json" >/dev/null 2>&1
"$G" synth --subjects 1 --duration 12 --seed 9 --out "$W/person" >/dev/null

"$G" adapt --model "$W/generic.json" --data "$W/person" --out "$W/personal.json" >"$W/out" 2>"$W/err" ||
  { cat "$W/err" >&2; fail "adapt on good data"; }
"$G" model-info "$W/personal.json" | grep -q "adapted (docs/method.md G40) from" || fail "model-info: no adaptation"
sha="$(sha256sum "$W/generic.json" | cut -d' ' -f1)"
"$G" model-info --json "$W/personal.json" | grep -q "\"sha256\": \"$sha\"" || fail "model-info --json: base sha256"

# Another joint layout: hip and knee columns in the other order.
mkdir "$W/layout"
cp "$W/person/"*_events.csv "$W/layout/"
for f in "$W/person/"*.csv; do
  case "$f" in *_events.csv|*_truth.csv) continue ;; esac
  sed '1s/.*/time_s,knee_l,hip_l,ankle_l,knee_r,hip_r,ankle_r/' "$f" >"$W/layout/$(basename "$f")"
done
expect_exit 2 "not in the trial format" "$G" adapt --model "$W/generic.json" --data "$W/layout" --out "$W/x.json"
# ... also beside a good trial: the file is an error, not silently skipped.
mkdir "$W/mixed"
cp "$W/person/"* "$W/mixed/"
cp "$W/layout/synth01_walk.csv" "$W/mixed/synth01_other.csv"
cp "$W/layout/synth01_walk_events.csv" "$W/mixed/synth01_other_events.csv"
expect_exit 2 "synth01_other.csv is not in the trial format" "$G" adapt --model "$W/generic.json" --data "$W/mixed" \
  --out "$W/x.json"

# Knee flexion negative (another sign convention) in a file with the right header.
mkdir "$W/flipped"
cp "$W/person/"*_events.csv "$W/flipped/"
for f in "$W/person/"*.csv; do
  case "$f" in *_events.csv|*_truth.csv) continue ;; esac
  awk -F, -v OFS=, 'NR > 1 { $3 = -$3; $6 = -$6 } { print }' "$f" >"$W/flipped/$(basename "$f")"
done
expect_exit 2 "sign convention" "$G" adapt --model "$W/generic.json" --data "$W/flipped" --out "$W/x.json"

# A file that is not a model; a missing folder; an empty folder; no plausible stride.
echo '{"format": "something-else"}' >"$W/notamodel.json"
expect_exit 2 "cannot use the generic model" "$G" adapt --model "$W/notamodel.json" --data "$W/person" --out "$W/x.json"
expect_exit 2 "not found" "$G" adapt --model "$W/generic.json" --data "$W/nowhere" --out "$W/x.json"
mkdir "$W/empty"
expect_exit 2 "no usable trial" "$G" adapt --model "$W/generic.json" --data "$W/empty" --out "$W/x.json"
expect_exit 2 "no usable stride" "$G" adapt --model "$W/generic.json" --data "$W/person" --out "$W/x.json" \
  --min-stride 2.4 --max-stride 2.5
[ ! -e "$W/x.json" ] || fail "a failed adapt wrote a model"
echo "cli_adapt: all checks passed"
