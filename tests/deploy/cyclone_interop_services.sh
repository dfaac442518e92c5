#!/usr/bin/env bash
# Cyclone DDS interop with the REAL services: cyclone_interop.sh with the encoder-bridge
# (replaying the fixture walk as subject "walker"), the estimator and the prediction service
# as publishers, on loopback (no profile: the loopback-only QoS, UDP only so Cyclone can read
# it). The Cyclone C subscriber must receive gait_state from the estimator and gait_events
# from the prediction service, including locked ones of "walker".
#
#   cyclone_interop_services.sh CYCLONE_SUB PROBE BIN_DIR MODEL WALK_CSV
set -euo pipefail
sub="$1"; probe="$2"; bin="$3"; model="$4"; walk="$5"
here="$(cd "$(dirname "$0")" && pwd)"
[ -s "$model" ] && [ -s "$walk" ] || { echo "FAIL: fixture files missing (deploy_services_fixture)"; exit 1; }
unset GAITCAST_DDS_PROFILE FASTRTPS_DEFAULT_PROFILES_FILE
export GAITCAST_DDS_DOMAIN=172 GAITCAST_DDS_TRANSPORTS=udp
export GAITCAST_INTEROP_COUNT=400 GAITCAST_INTEROP_LOCKED_SUBJECT=walker
export GAITCAST_INTEROP_PUBLISHERS="'$bin/gaitcast-prediction' --model '$model' &
'$bin/gaitcast-estimator' --model '$model' &
sleep 0.5
'$bin/gaitcast-encoder-bridge' --replay '$walk' --set replay.subject_ids=walker --set synthetic.subjects=0 --set bridge.wait_for_readers=1 &
wait"
exec "$here/cyclone_interop.sh" "$sub" "$probe"
