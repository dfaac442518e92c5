#!/usr/bin/env bash
# Cyclone DDS interop on loopback: a Cyclone DDS C subscriber (gaitcast-cyclone-sub, types from
# idlc on the same idl/gaitcast.idl) must receive gait_state and gait_events written by Fast DDS
# through the project's own writer helpers (no type information announced, @final types).
#
#   cyclone_interop.sh CYCLONE_SUB PROBE
#
# Publishers: the stand-in probes by default. GAITCAST_INTEROP_PUBLISHERS replaces them by a
# command (run with bash -c, stopped with SIGINT at the end) that runs on domain
# $GAITCAST_DDS_DOMAIN with the loopback QoS, e.g. the real services
# (cyclone_interop_services.sh). GAITCAST_INTEROP_COUNT: samples of each topic to wait for;
# GAITCAST_INTEROP_LOCKED_SUBJECT: also require locked gait_state and gait_events of that
# subject (real estimates, not only the start-up ones).
#
# Network safety: Fast DDS uses its loopback QoS (UDP on 127.0.0.1 only, no shared memory);
# Cyclone is restricted to lo by CYCLONEDDS_URI. Cyclone treats lo as not multicast-capable,
# so the URI enables multicast on it: both then discover through 239.255.0.1 joined on lo only.
set -euo pipefail

sub="$1"
probe="$2"
export GAITCAST_DDS_DOMAIN="${GAITCAST_DDS_DOMAIN:-173}"
count="${GAITCAST_INTEROP_COUNT:-40}"
locked_subject="${GAITCAST_INTEROP_LOCKED_SUBJECT:-}"
export CYCLONEDDS_URI='<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces></General><Tracing><Verbosity>warning</Verbosity><OutputFile>stderr</OutputFile></Tracing></Domain></CycloneDDS>'
default_publishers="'$probe' pub --topic gait_state --count $count --rate 50 --subject interop1 --linger 3 &
'$probe' pub --topic gait_events --count $count --rate 50 --subject interop1 --linger 3 &
wait"
publishers="${GAITCAST_INTEROP_PUBLISHERS:-$default_publishers}"

logs="$(mktemp -d)"
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -INT -- "-$p" 2>/dev/null || true; done
  # Services shut down cleanly on SIGINT (no /dev/shm leftovers); give them up to 10 s.
  for _ in $(seq 100); do
    local alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.1
  done
  for p in "${pids[@]}"; do kill -KILL -- "-$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
  rm -rf "$logs"
}
trap cleanup EXIT

# Subscriber first, so the publishers' writers find it when they wait for a reader.
setsid "$sub" --domain "$GAITCAST_DDS_DOMAIN" --state $((count * 3 / 4)) --events $((count * 3 / 4)) \
  --timeout 40 --print >"$logs/sub.log" 2>&1 &
sub_pid=$!
pids+=("$sub_pid")
setsid bash -c "$publishers" >"$logs/pub.log" 2>&1 &
pids+=("$!")

rc=0
wait "$sub_pid" || rc=$?
echo "--- Cyclone subscriber (last lines)"; tail -n 5 "$logs/sub.log"
echo "--- Fast DDS publishers"; grep -E '^probe:|rror' "$logs/pub.log" || true
if [ $rc -ne 0 ]; then
  echo "FAIL: the Cyclone DDS subscriber did not get enough samples (exit $rc)"; cat "$logs/sub.log"
  exit 1
fi
if [ -n "$locked_subject" ]; then
  ls=$(grep -c "^gait_state  subject=$locked_subject .*locked=1" "$logs/sub.log" || true)
  le=$(grep -c "^gait_events subject=$locked_subject .*locked=1" "$logs/sub.log" || true)
  echo "locked samples of $locked_subject received by Cyclone: gait_state $ls, gait_events $le"
  grep -m 1 "^gait_events subject=$locked_subject .*locked=1" "$logs/sub.log" || true
  if [ "$ls" -lt 10 ] || [ "$le" -lt 10 ]; then
    echo "FAIL: fewer than 10 locked samples of each topic for $locked_subject"; tail -n 20 "$logs/pub.log"; exit 1
  fi
fi
echo "PASS: Cyclone DDS received Fast DDS gait_state and gait_events"
