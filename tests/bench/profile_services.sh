#!/usr/bin/env bash
# Profiles the three services under N synthetic subjects at 100 Hz (docs/services.md, "Where
# the time goes"): CPU share and context switches per second of each process over 4 s, then
# `perf record` of the chosen services for 10 s. Run it inside a private network namespace:
#
#   unshare -nm bash -c 'mount -t tmpfs tmpfs /dev/shm && ip link set lo up &&
#     tests/bench/profile_services.sh build MODEL.json 100 /tmp/prof estimator,prediction [--call-graph]'
#
# (services "none": the counters only)
# then `perf report -i /tmp/prof/estimator.data --sort dso` (or --sort sym). Every process runs
# at nice -15 in this shell's session, as service_bench.py runs them.
set -euo pipefail
[ $# -ge 5 ] || { sed -n '2,10p' "$0"; exit 2; }
build="$1"; model="$2"; subjects="$3"; out="$4"; which="$5"; graph="${6:-}"
command -v perf >/dev/null || { echo "perf not found (Debian: linux-perf)"; exit 2; }
[ -x "$build/bin/gaitcast" ] || { echo "$build/bin/gaitcast not built (its wait-ready is used)"; exit 2; }
bin="$build/bin"; mkdir -p "$out"
common=(--domain 77 --set dds.transports=udp+shm --log-level warn)
declare -A pid
pids=()
# SIGTERM, not SIGINT: a background job of a script starts with SIGINT ignored, and a signal
# sent before a service has installed its handler would be lost. SIGKILL after 15 s.
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 150); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2>/dev/null || true
  done
  wait 2>/dev/null || true
}
trap cleanup EXIT
start() { local name="$1"; shift; nice -n -15 "$@" >"$out/$name.log" 2>&1 & pid[$name]=$!; pids+=($!); }
start prediction "$bin/gaitcast-prediction" --model "$model" "${common[@]}"
start estimator "$bin/gaitcast-estimator" --model "$model" --workers 2 "${common[@]}"
"$bin/gaitcast" wait-ready --domain 77 --service estimator,prediction --transports udp+shm --timeout 20 >/dev/null
start bridge "$bin/gaitcast-encoder-bridge" --synthetic "$subjects" --rate 100 --duration 30 \
  --set bridge.wait_for_readers=1 --set bridge.stagger_slots=10 "${common[@]}"
start probe "$bin/gaitcast-service-probe" --domain 77 --warmup 4 --duration 20 --decimation 1 \
  --transports udp+shm --subjects "$subjects" --no-states
# Counters of every thread of a process: voluntary + involuntary switches, utime + stime ticks.
counters() { local p="$1" t s=0; for t in /proc/"$p"/task/*; do
  s=$((s + $(awk '/ctxt_switches/ {a += $2} END {print a + 0}' "$t/status" 2>/dev/null || echo 0))); done
  echo "$s $(awk '{print $14 + $15}' /proc/"$p"/stat)"; }
sleep 5  # the probe's warm-up: discovery and lock-on (a window to measure in, not a condition)
declare -A c0
for n in bridge estimator prediction; do c0[$n]="$(counters "${pid[$n]}")"; done
sleep 4
tck="$(getconf CLK_TCK)"
for n in bridge estimator prediction; do
  read -r s0 u0 <<<"${c0[$n]}"; read -r s1 u1 <<<"$(counters "${pid[$n]}")"
  printf '%-10s context switches/s %7d  CPU %3d %%\n' "$n" $(((s1 - s0) / 4)) $(((u1 - u0) * 100 / tck / 4))
done | tee "$out/counters.txt"
[ "$which" != none ] || exit 0
perf_pids=()
for n in ${which//,/ }; do
  [ -n "${pid[$n]:-}" ] || { echo "unknown service $n (bridge, estimator, prediction)"; exit 2; }
  perf record -F 299 ${graph:+--call-graph dwarf,16384} -o "$out/$n.data" -p "${pid[$n]}" -- sleep 10 >/dev/null 2>&1 &
  perf_pids+=($!)
done
wait "${perf_pids[@]}"
printf 'perf data: %s\n' "$out"/*.data
