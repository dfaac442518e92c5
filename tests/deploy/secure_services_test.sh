#!/usr/bin/env bash
# DDS Security with the REAL services: the three services under the `secure` profile (each its
# own identity from the test PKI), started through deploy/launch, then at once:
#   - the example controller as controller-1 must get locked gait_events and ok horizon
#     replies (the demo pipeline works, authenticated, access-controlled and encrypted);
#   - a participant without security plugins (the project's plain loopback QoS) must match
#     and receive nothing of gait_events or joint_state;
#   - "intruder", a certificate from another CA claiming CN=controller-1, must match and
#     receive nothing;
#   - "monitor", whose grant lacks gait_events, gets its gait_events reader refused by access
#     control (probe exit 3), while its granted gait_state reader receives the estimator's
#     samples (so the refusal is about that topic, not a broken identity).
#
#   secure_services_test.sh BIN_DIR PROBE PKI_DIR MODEL WALK_CSV OUT_DIR
set -euo pipefail
bin="$1"; probe="$2"; pki="$3"; model="$4"; walk="$5"; out="$6/secure-services"
here="$(cd "$(dirname "$0")" && pwd)"
launch="$(cd "$here/../../deploy" && pwd)/launch"
secure_xml="$pki/profiles/secure.xml"
[ -s "$secure_xml" ] || { echo "FAIL: $secure_xml missing (fixture deploy_make_test_pki)"; exit 1; }
[ -s "$model" ] && [ -s "$walk" ] || { echo "FAIL: fixture files missing (deploy_services_fixture)"; exit 1; }
rm -rf "$out"; mkdir -p "$out"
domain=177
GAITCAST_BUILD_DIR="$(cd "$bin/.." && pwd)"
export GAITCAST_BUILD_DIR GAITCAST_DDS_DOMAIN=$domain
unset GAITCAST_DDS_PROFILE ROS_DISCOVERY_SERVER
export FASTRTPS_DEFAULT_PROFILES_FILE="$secure_xml"
export GAITCAST_PROFILE_PREDICTION=gaitcast_secure_prediction
export GAITCAST_PROFILE_ESTIMATOR=gaitcast_secure_estimator
export GAITCAST_PROFILE_ENCODER_BRIDGE=gaitcast_secure_encoder-bridge
export GAITCAST_PROFILE_MONITOR=gaitcast_secure_monitor
run=("$launch" --run-dir "$out/run" --domain "$domain")
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  "${run[@]}" stop >/dev/null || true
}
trap cleanup EXIT

# One after the other (docs/deployment.md: simultaneous secure starts can miss a match).
"${run[@]}" start --model "$model" --replay "$walk" --subject walker --wait-readers 1 \
  --ready-timeout 30 prediction estimator encoder-bridge

P="$probe"
# The two readers that must receive (run again alone if they match nothing, below).
controller=("$bin/gaitcast-controller-example" --profile gaitcast_secure_controller-1 --subject walker
  --expect-events 30 --expect-replies 3 --query-period 0.2 --print-period 2 --duration 40)
monitor_state=("$P" sub --profile gaitcast_secure_monitor --topic gait_state --subject walker --expect 20 --timeout 30)
"${controller[@]}" >"$out/controller.log" 2>"$out/controller.err" & pids+=($!); c_pid=$!
"$P" sub --profile "" --subject "" --topic gait_events --expect-none --timeout 12 >"$out/plain-events.log" 2>&1 & pids+=($!); plain_e=$!
"$P" sub --profile "" --subject "" --topic joint_state --expect-none --timeout 12 >"$out/plain-joints.log" 2>&1 & pids+=($!); plain_j=$!
"$P" sub --profiles-file "$pki/untrusted/intruder.xml" --profile gaitcast_intruder --subject "" --topic gait_events \
  --expect-none --timeout 12 >"$out/intruder.log" 2>&1 & pids+=($!); intr=$!
"$P" sub --profile gaitcast_secure_monitor --topic gait_events --expect 1 --timeout 12 >"$out/monitor-events.log" 2>&1 & pids+=($!); mon_e=$!
"${monitor_state[@]}" >"$out/monitor-state.log" 2>&1 & pids+=($!); mon_s=$!

fail=0
last_line() { grep -hE '^(probe|controller):' "$out/$1.log" | tail -n 1 || true; }
result() {  # NAME PID EXPECTED_RC
  local rc=0; wait "$2" || rc=$?
  local last; last="$(last_line "$1")"
  if [ "$rc" -eq "$3" ]; then echo "ok   $1 (exit $rc): $last"; return 0; fi
  echo "FAIL $1: exit $rc, expected $3: $last"; return 1
}
# Fast DDS 2.9.1's known secure-discovery fault (docs/deployment.md section 5, "Seen in
# practice"): among participants started at once, one pair may never match. A reader that
# must receive is retried once, alone and saying so, only when it matched nothing at all.
never_matched() {  # NAME
  local last; last="$(last_line "$1")"
  case "$1" in
    controller) [[ "$last" == *"locked events 0, ok replies 0, other replies 0"* ]] ;;
    *) [[ "$last" == *" matched=0 "* ]] ;;
  esac
}
retry_alone() {  # NAME COMMAND...: fails unless NAME matched nothing and then passes alone
  local name="$1"; shift
  never_matched "$name" || return 1
  echo "retry $name: it matched nothing (Fast DDS 2.9.1 secure discovery, docs/deployment.md section 5): once more, alone"
  mv "$out/$name.log" "$out/$name.first.log"
  local rc=0; "$@" >"$out/$name.log" 2>>"$out/$name.err" || rc=$?
  local last; last="$(last_line "$name")"
  if [ "$rc" -eq 0 ]; then echo "ok   $name on retry: $last"; return 0; fi
  echo "FAIL $name on retry: exit $rc: $last"; return 1
}
ctrl_ok=1; state_ok=1
result controller $c_pid 0 || ctrl_ok=0
result plain-events $plain_e 0 || fail=1
result plain-joints $plain_j 0 || fail=1
result intruder $intr 0 || fail=1
result monitor-events $mon_e 3 || fail=1
result monitor-state $mon_s 0 || state_ok=0
pids=()
[ $ctrl_ok -eq 1 ] || retry_alone controller "${controller[@]}" || fail=1
[ $state_ok -eq 1 ] || retry_alone monitor-state "${monitor_state[@]}" || fail=1
"${run[@]}" status || { echo "FAIL: a secured service died (logs in $out/run)"; fail=1; }
if [ $fail -ne 0 ]; then
  for f in "$out"/run/*.log "$out"/controller.err; do echo "----- $f"; tail -n 15 "$f"; done
  exit 1
fi
echo "PASS: secure profile with the real services: controller-1 served; plain, forged and unpermitted readers got nothing"
