#!/usr/bin/env bash
# `gaitcast wait-ready` and deploy/launch's readiness on the real services (loopback, domain
# given): launch starts prediction, estimator and an encoder-bridge (1 synthetic subject) and
# returns only once each reports health ok on gaitcast/service_status; wait-ready then
# succeeds for all three, times out naming the one missing when the bridge is stopped, and
# does not take a stopped service for up.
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
echo "wait_ready_test: ok ($(grep -hv '^\[fastdds' "$out/all.out" | tr '\n' ';'))"
