#!/usr/bin/env bash
# Fail-over across two hosts (docs/method.md G32, docs/services.md "Fail-over"): namespaces
# "exo" and "labpc" joined by a veth pair (deploy/netns-two-hosts) with the exo-labpc profile.
# exo: the encoder-bridge (two synthetic subjects) and the STANDBY estimator + prediction
# service (strength 1); labpc: failover_test.py, which starts the PRIMARY pair (strength 10) and
# gaitcast-failover-probe, kills the primary with SIGKILL, restarts it and checks the gaps and
# the takeover. Every process runs with dds.ownership = exclusive (GAITCAST_DDS_OWNERSHIP).
#
#   failover_test.sh BIN_DIR MODEL OUT_DIR
# Exit 77 (skipped) without root.
set -euo pipefail
bin="$1"; model="$2"; out="$3/failover"
here="$(cd "$(dirname "$0")" && pwd)"
deploy="$(cd "$here/../../deploy" && pwd)"
exo_ip=10.77.0.1
labpc_ip=10.77.0.2
if [ "$(id -u)" -ne 0 ]; then
  echo "SKIP: the fail-over test needs root to create network namespaces"; exit 77
fi
[ -s "$model" ] || { echo "FAIL: model $model missing (fixture deploy_services_fixture)"; exit 1; }
rm -rf "$out"
mkdir -p "$out"
"$deploy/profiles/render" "$deploy/profiles/exo-labpc.xml" -o "$out/profile.xml" \
  -s GAITCAST_EXO_IP=$exo_ip -s GAITCAST_LABPC_IP=$labpc_ip
export FASTRTPS_DEFAULT_PROFILES_FILE="$out/profile.xml"
export GAITCAST_DDS_DOMAIN=170 GAITCAST_DDS_OWNERSHIP=exclusive

exo="GAITCAST_DDS_PROFILE=gaitcast_exo"
standby="--set service.instance=standby"
rc=0
"$deploy/netns-two-hosts" --exo-ip $exo_ip --labpc-ip $labpc_ip --log-dir "$out/logs" --timeout 50 --settle 1 \
  --exo-bg "$exo exec '$bin/gaitcast-encoder-bridge' --synthetic 2 --set synthetic.prefix=exo" \
  --exo-bg "$exo exec '$bin/gaitcast-estimator' --model '$model' $standby --set estimator.ownership_strength=1" \
  --exo-bg "$exo exec '$bin/gaitcast-prediction' --model '$model' $standby --set prediction.ownership_strength=1" \
  --labpc "GAITCAST_LABPC_PROFILE=gaitcast_labpc exec python3 '$here/failover_test.py' '$bin' '$model' exo01 exo02" \
  || rc=$?
[ $rc -eq 77 ] && { echo "SKIP: network namespaces unavailable"; exit 77; }
grep -h '^failover:' "$out"/logs/*.log 2>/dev/null || true
[ $rc -eq 0 ] || { echo "FAIL: fail-over run failed (logs: $out/logs)"; exit 1; }
echo "PASS: fail-over of estimator and prediction service across two hosts"
