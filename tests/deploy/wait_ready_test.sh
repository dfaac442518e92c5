#!/usr/bin/env bash
# `gaitcast wait-ready` and deploy/launch's readiness on the real services (loopback, domain
# given): launch starts prediction, estimator and an encoder-bridge (1 synthetic subject) and
# returns only once each reports health ok on gaitcast/service_status; wait-ready then
# succeeds for all three, times out naming the one missing when the bridge is stopped, and
# does not take a stopped service for up; a service started with NOTIFY_SOCKET sends systemd
# READY=1 and then STOPPING=1.
#   wait_ready_test.sh BUILD_DIR MODEL OUT DOMAIN
set -euo pipefail
build="$1" model="$2" out="$3/wait-ready" domain="$4"
root="$(cd "$(dirname "$0")/../.." && pwd)"
gaitcast="$build/bin/gaitcast"
unset GAITCAST_DDS_PROFILE FASTRTPS_DEFAULT_PROFILES_FILE ROS_DISCOVERY_SERVER GAITCAST_PROFILE_MONITOR
export GAITCAST_BUILD_DIR="$build" GAITCAST_DDS_TRANSPORTS=udp
launch=("$root/deploy/launch" --run-dir "$out/run" --domain "$domain")
rm -rf "$out"
mkdir -p "$out"
trap '"${launch[@]}" stop >/dev/null 2>&1 || true' EXIT
fail() { echo "wait_ready_test: FAIL: $*" >&2; exit 1; }

"${launch[@]}" start --model "$model" --synthetic 1 --ready-timeout 30 prediction estimator encoder-bridge \
  || fail "launch start did not see the services up"
for s in prediction estimator encoder-bridge; do
  grep -q "^$s: ok" "$out/run/$s.ready" || fail "$s: launch's wait did not record health ok: $(cat "$out/run/$s.ready")"
done

"$gaitcast" wait-ready --service prediction,estimator,encoder-bridge --domain "$domain" --timeout 20 \
  >"$out/all.out" 2>&1 || fail "wait-ready for the three running services: $(cat "$out/all.out")"
[ "$(grep -cE '^(prediction|estimator|encoder-bridge): (ok|degraded)' "$out/all.out")" -eq 3 ] \
  || fail "expected three up lines: $(cat "$out/all.out")"

"${launch[@]}" stop encoder-bridge >/dev/null
rc=0
"$gaitcast" wait-ready --service prediction,estimator,encoder-bridge --domain "$domain" --timeout 6 \
  >"$out/missing.out" 2>&1 || rc=$?
[ "$rc" -eq 1 ] || fail "wait-ready with the bridge stopped: exit $rc, expected 1: $(cat "$out/missing.out")"
grep -q "not up after 6.0 s on domain $domain: encoder-bridge$" "$out/missing.out" \
  || fail "the timeout message must name the bridge only: $(cat "$out/missing.out")"

rc=0
"$gaitcast" wait-ready --service no-such-service --domain "$domain" --timeout 1 >"$out/usage.out" 2>&1 || rc=$?
[ "$rc" -eq 2 ] || fail "an unknown service name: exit $rc, expected 2 (usage)"
# sd_notify: a service sends READY=1 to $NOTIFY_SOCKET once up and STOPPING=1 when it stops
# (the units' Type=notify). A listener stands in for systemd.
"${launch[@]}" stop >/dev/null
sock="$out/notify.sock"
python3 - "$sock" >"$out/notify.out" 2>&1 <<'PY' &
import socket, sys, time
s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
s.bind(sys.argv[1])
s.settimeout(1.0)
got, deadline = [], time.monotonic() + 40
while "STOPPING=1" not in got and time.monotonic() < deadline:
    try:
        got.append(s.recv(256).decode())
    except socket.timeout:
        pass
print(" ".join(got))
PY
listener=$!
for _ in $(seq 100); do [ -S "$sock" ] && break; sleep 0.05; done
[ -S "$sock" ] || fail "the notify listener did not bind $sock"
NOTIFY_SOCKET="$sock" "$build/bin/gaitcast-prediction" --model "$model" --domain "$domain" \
  >"$out/notify-prediction.log" 2>&1 </dev/null &
svc=$!
"$gaitcast" wait-ready --service prediction --domain "$domain" --timeout 20 >/dev/null 2>&1 \
  || fail "the directly started prediction service did not come up"
kill -INT "$svc"
wait "$svc" || fail "gaitcast-prediction exited non-zero after SIGINT: $(tail -n 3 "$out/notify-prediction.log")"
wait "$listener"
[ "$(cat "$out/notify.out")" = "READY=1 STOPPING=1" ] || fail "sd_notify datagrams: '$(cat "$out/notify.out")', expected 'READY=1 STOPPING=1'"

echo "wait_ready_test: ok ($(grep -hv '^\[fastdds' "$out/all.out" | tr '\n' ';'))"
