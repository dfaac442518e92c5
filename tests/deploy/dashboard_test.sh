#!/usr/bin/env bash
# gaitcast-dashboard against the real services: two synthetic subjects through the
# encoder-bridge, estimator and prediction service (deploy/launch, loopback QoS), the dashboard
# with an access token on 127.0.0.1 and a free port.
#
#   dashboard_test.sh api     BIN_DIR MODEL OUT_DIR DOMAIN
#   dashboard_test.sh browser BIN_DIR MODEL OUT_DIR DOMAIN [SCREENSHOT]
# api: dashboard_check.py (401s, JSON endpoints with two fresh subjects, /events >= 10 Hz).
# browser: headless Chromium loads the page (dashboard_browser.py): both panels live, a screenshot
# (copied to SCREENSHOT when given, e.g. docs/figures/dashboard.png). Exit 77 (skip) only when
# chromium is not installed. Every wait has a deadline; every process started is stopped by pid.
set -euo pipefail
mode="$1"; bin="$2"; model="$3"; out="$4/dashboard-$1"; domain="$5"; shot_dest="${6:-}"
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
subjects=(dash01 dash02)
chromium_bin=""
if [ "$mode" = browser ]; then
  chromium_bin="$(command -v chromium || command -v chromium-browser || true)"
  [ -n "$chromium_bin" ] || { echo "SKIP: chromium not installed (apt install chromium; deploy/install-deps)"; exit 77; }
fi
[ -s "$model" ] || { echo "FAIL: $model missing (fixture deploy_services_fixture)"; exit 1; }
rm -rf "$out"; mkdir -p "$out"
unset GAITCAST_DDS_PROFILE FASTRTPS_DEFAULT_PROFILES_FILE ROS_DISCOVERY_SERVER
unset GAITCAST_PROFILE_PREDICTION GAITCAST_PROFILE_ESTIMATOR GAITCAST_PROFILE_ENCODER_BRIDGE
export GAITCAST_DDS_TRANSPORTS=udp GAITCAST_DDS_DOMAIN="$domain"
GAITCAST_BUILD_DIR="$(cd "$bin/.." && pwd)"
export GAITCAST_BUILD_DIR
launch=("$root/deploy/launch" --run-dir "$out/run" --domain "$domain")
token="t0k-$RANDOM$RANDOM"
dash_pid=""
cleanup() {
  local rc=$?
  if [ -n "$dash_pid" ] && kill -0 "$dash_pid" 2>/dev/null; then
    kill -INT "$dash_pid"
    for _ in $(seq 100); do kill -0 "$dash_pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$dash_pid" 2>/dev/null || true
  fi
  "${launch[@]}" stop >/dev/null 2>&1 || true
  exit "$rc"
}
trap cleanup EXIT

"${launch[@]}" start --model "$model" --synthetic 2 --bridge-arg --set --bridge-arg synthetic.prefix=dash \
  --ready-timeout 30 prediction estimator encoder-bridge
# The token comes from the environment: it must not show in the log (checked below).
GAITCAST_DASHBOARD_TOKEN="$token" "$bin/gaitcast-dashboard" --model "$model" --port 0 --domain "$domain" \
  >"$out/dashboard.log" 2>&1 </dev/null &
dash_pid=$!
url=""
deadline=$((SECONDS + 20))
while [ -z "$url" ]; do
  url="$(grep -o 'serving http://127.0.0.1:[0-9]*' "$out/dashboard.log" | head -n 1 | sed 's/^serving //' || true)"
  kill -0 "$dash_pid" 2>/dev/null || { cat "$out/dashboard.log"; echo "FAIL: gaitcast-dashboard exited"; exit 1; }
  [ "$SECONDS" -lt "$deadline" ] || { cat "$out/dashboard.log"; echo "FAIL: no 'serving' line in 20 s"; exit 1; }
  [ -n "$url" ] || sleep 0.1
done
echo "dashboard at $url (log $out/dashboard.log)"
if grep -q -- "$token" "$out/dashboard.log"; then echo "FAIL: the access token is in the log"; exit 1; fi

if [ "$mode" = api ]; then
  python3 "$here/dashboard_check.py" "$url" "$token" "${subjects[@]}"
  exit 0
fi

# --- browser: wait until the JSON says both subjects are live, then let Chromium load the page.
deadline=$((SECONDS + 30))
until curl -sf "$url/api/subject/dash02?token=$token" | grep -q '"locked":true' &&
      curl -sf "$url/api/subject/dash01?token=$token" | grep -q '"locked":true'; do
  [ "$SECONDS" -lt "$deadline" ] || { echo "FAIL: subjects not locked within 30 s"; exit 1; }
  sleep 0.2
done
# The page's /events stream never ends, so Chromium's --dump-dom/--screenshot (taken at the
# load event) come too early; dashboard_browser.py waits over the DevTools pipe instead.
python3 "$here/dashboard_browser.py" "$chromium_bin" "$url/?token=$token" "$out/chromium-profile" \
  "$out/dom.html" "$out/dashboard.png" "${subjects[@]}" || true
fails=0
for s in "${subjects[@]}"; do
  if grep -Eq "data-subject=\"$s\" data-live=\"1\" data-frames=\"[0-9]+\"" "$out/dom.html"; then
    echo "ok   panel $s live in the page"
  else
    echo "FAIL panel $s not live in the page"; fails=$((fails + 1))
  fi
done
frames="$(grep -o 'live: 2 subject(s), frame [0-9]*' "$out/dom.html" | grep -o '[0-9]*$' || echo 0)"
hz="$(grep -o 'live: 2 subject(s), frame [0-9]*, [0-9.]* Hz' "$out/dom.html" | sed 's/.*, \([0-9.]*\) Hz/\1/' || echo 0)"
# The page's own count: frames rendered over the time since its first one.
if [ "${frames:-0}" -ge 10 ] && awk -v h="${hz:-0}" 'BEGIN{exit !(h >= 10)}'; then echo "ok   $frames /events frames rendered at $hz Hz"
else echo "FAIL ${frames:-0} frames rendered at ${hz:-0} Hz (want >= 10 frames, >= 10 Hz)"; fails=$((fails + 1)); fi
countdowns="$(grep -o 'class="countdown">[0-9.-]* ±[0-9.]*' "$out/dom.html" | wc -l)"
if [ "$countdowns" -eq 16 ]; then echo "ok   16 countdowns with sigma (2 subjects x 2 legs x 4 events)"
else echo "FAIL $countdowns countdowns with sigma, expected 16"; fails=$((fails + 1)); fi
if ! { grep -q '>tracking<' "$out/dom.html" && grep -q '>locked<' "$out/dom.html"; }; then
  echo "FAIL no lock state shown"; fails=$((fails + 1))
fi
if ! { grep -q 'prediction/main: [a-z]*, 2 subj' "$out/dom.html" && grep -q 'estimator/main: [a-z]*, 2 subj' "$out/dom.html"; }; then
  echo "FAIL service health not shown"; fails=$((fails + 1))
fi
size=$(stat -c %s "$out/dashboard.png" 2>/dev/null || echo 0)
if [ "$size" -gt 20000 ]; then echo "ok   screenshot $out/dashboard.png ($size bytes)"
else echo "FAIL screenshot missing or blank ($size bytes)"; fails=$((fails + 1)); fi
[ "$fails" -eq 0 ] || { echo "FAIL: $fails browser check(s); page in $out/dom.html"; exit 1; }
if [ -n "$shot_dest" ]; then cp "$out/dashboard.png" "$shot_dest"; echo "screenshot copied to $shot_dest"; fi
echo "PASS: dashboard in headless Chromium"
