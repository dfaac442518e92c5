#!/usr/bin/env bash
# `gaitcast record` with the REAL encoder-bridge: record_test.sh, the bridge replaying the
# fixture's 6 s trial once as subject rec1 (plus a synthetic subject other101 that must not be
# recorded); the recorded angles are checked against the trial file.
#
#   record_services.sh GAITCAST PROBE BIN_DIR TRIAL_CSV OUT_DIR
set -euo pipefail
gaitcast="$1"; probe="$2"; bin="$3"; trial="$4"; out="$5"
here="$(cd "$(dirname "$0")" && pwd)"
[ -s "$trial" ] || { echo "FAIL: $trial missing (fixture deploy_services_fixture)"; exit 1; }
unset GAITCAST_DDS_PROFILE FASTRTPS_DEFAULT_PROFILES_FILE
export GAITCAST_DDS_DOMAIN=175 GAITCAST_DDS_TRANSPORTS=udp
export GAITCAST_RECORD_SOURCE="$trial"
export GAITCAST_RECORD_PUBLISHER="exec '$bin/gaitcast-encoder-bridge' --rate 100 --replay '$trial' --set replay.subject_ids=rec1 --set synthetic.subjects=1 --set synthetic.prefix=other1 --set synthetic.walk_s=6 --set bridge.loop=false --set bridge.wait_for_readers=1 --set bridge.wait_timeout_s=10"
exec "$here/record_test.sh" "$gaitcast" "$probe" "$out"
