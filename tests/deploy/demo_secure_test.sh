#!/usr/bin/env bash
# deploy/demo under DDS Security, retried once only for Fast DDS 2.9.1's known secure-discovery
# fault: a secured participant that never matches its peers (docs/deployment.md section 5,
# "Seen in practice"; the encoder-bridge then logs "only 0 of N joint_state readers matched").
# Any other failure fails at once; the retry is printed.
set -uo pipefail
demo="$1"
bridge_log="${GAITCAST_DEMO_DIR:?}/run/encoder-bridge.log"
"$demo" && exit 0
rc=$?
if grep -q "only 0 of [0-9]* joint_state readers matched" "$bridge_log" 2>/dev/null; then
  echo "demo_secure_test: the encoder-bridge matched no reader (Fast DDS 2.9.1 secure discovery, docs/deployment.md section 5): retrying once"
  exec "$demo"
fi
exit "$rc"
