#!/usr/bin/env bash
# The two-host test (two_host_test.sh) with the REAL services: encoder-bridge (synthetic
# subject exo01) + estimator in namespace "exo", prediction service + the example controller
# in "labpc", with the example configs of deploy/config and the rendered profile. Passes when
# the controller, across the veth link, got locked gait_events and ok horizon replies
# (--expect-events / --expect-replies) and no multicast crossed the link.
#
#   two_host_services.sh PROFILE BIN_DIR MODEL PROBE OUT_DIR
#     PROFILE: exo-labpc | discovery-server-xml   (the plain-server form puts the prediction
#     service on the server's host, which is not a services scenario: tests/deploy/README.md)
# Exit 77 (skipped) without root.
set -euo pipefail
kind="$1"; bin="$2"; model="$3"; probe="$4"; out="$5"
here="$(cd "$(dirname "$0")" && pwd)"
cfg="$(cd "$here/../../deploy/config" && pwd)"
case "$kind" in exo-labpc|discovery-server-xml) ;; *) echo "two_host_services.sh: no services scenario for '$kind'" >&2; exit 2 ;; esac
[ -s "$model" ] || { echo "FAIL: model $model missing (fixture deploy_services_fixture)"; exit 1; }

export GAITCAST_TWO_HOST_SCENARIO=services
# Expanded inside the namespaces (two_host_test.sh exports the *_PROFILE variables there).
export GAITCAST_EXO_BG="GAITCAST_DDS_PROFILE=\$GAITCAST_EXO_PROFILE '$bin/gaitcast-encoder-bridge' -c '$cfg/exo/encoder-bridge.json' --set bridge.wait_for_readers=1 &
GAITCAST_DDS_PROFILE=\$GAITCAST_EXO_PROFILE '$bin/gaitcast-estimator' -c '$cfg/exo/estimator.json' --model '$model' &
wait"
export GAITCAST_LABPC_BG="GAITCAST_DDS_PROFILE=\$GAITCAST_LABPC_PROFILE exec '$bin/gaitcast-prediction' -c '$cfg/labpc/prediction.json' --model '$model'"
export GAITCAST_LABPC_CHECK="GAITCAST_DDS_PROFILE=\$GAITCAST_LABPC_PROFILE '$bin/gaitcast-controller-example' --subject exo01 --expect-events 50 --expect-replies 3 --query-period 0.2 --print-period 2 --duration 40"
exec "$here/two_host_test.sh" "$kind" "$probe" "$out/services"
