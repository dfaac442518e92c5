#!/usr/bin/env bash
# Fixture of the deployment tests that run the real services: a gait model and two walks.
#
#   services_fixture.sh GAITCAST OUT_DIR
# Writes OUT_DIR/services/: model.json (gaitcast train on 6 synthetic subjects, 40 s each),
# walk/ (a held-out synthetic subject, 20 s, with events: the encoder-bridge's replay source)
# and rec/ (another one, 6 s, for the record test). A few seconds; no DDS.
set -euo pipefail
gaitcast="$1"
out="$2/services"
rm -rf "$out"
mkdir -p "$out"
"$gaitcast" synth --subjects 6 --duration 40 --seed 11 --out "$out/train" >"$out/synth.log"
"$gaitcast" synth --subjects 1 --duration 20 --seed 12 --out "$out/walk" >>"$out/synth.log"
"$gaitcast" synth --subjects 1 --duration 6 --seed 13 --noise-deg 0 --out "$out/rec" >>"$out/synth.log"
"$gaitcast" train --calibration-folds 0 --data "$out/train" --out "$out/model.json" >"$out/train.log" 2>&1 \
  || { cat "$out/train.log"; exit 1; }
tail -n 1 "$out/train.log"
for f in model.json walk/synth01_walk.csv walk/synth01_walk_events.csv rec/synth01_walk.csv; do
  [ -s "$out/$f" ] || { echo "FAIL: $out/$f not written"; exit 1; }
done
echo "PASS: services fixture in $out"
