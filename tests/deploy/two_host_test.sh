#!/usr/bin/env bash
# Two-host test of a networked profile: namespaces "exo" and "labpc" joined by a veth pair
# (deploy/netns-two-hosts), the profile rendered with their addresses, publishers on the
# exoskeleton side, subscribers on the lab PC side; samples must arrive and no multicast packet
# may cross the link.
#
#   two_host_test.sh PROFILE PROBE OUT_DIR
#     PROFILE: exo-labpc | discovery-server | discovery-server-xml
#       discovery-server-xml: `fastdds discovery -x gaitcast_ds_server@profile.xml` in labpc,
#         publishers in exo, subscribers in labpc (the deployment the docs recommend);
#       discovery-server: the plain `fastdds discovery -i 0 -l IP -p 11811` in labpc as a
#         host of its own, publishers and subscribers in exo, discovering each other only
#         through it. (A plain server cannot reach whitelisted participants on its own host:
#         deploy/profiles/discovery-server.xml.)
#
# Scenario: stand-in probes of the real IDL types (default). The real services plug in through
# GAITCAST_TWO_HOST_SCENARIO=services and the GAITCAST_EXO_BG / GAITCAST_LABPC_BG /
# GAITCAST_LABPC_CHECK commands (tests/deploy/README.md). Exit 77 (skipped) without root.
set -euo pipefail

kind="$1"
probe="$2"
out="$3/two-host-$kind"
here="$(cd "$(dirname "$0")" && pwd)"
deploy="$(cd "$here/../../deploy" && pwd)"
exo_ip=10.77.0.1
labpc_ip=10.77.0.2

if [ "$(id -u)" -ne 0 ]; then
  echo "SKIP: the two-host test needs root to create network namespaces"; exit 77
fi
rm -rf "$out"
mkdir -p "$out"

case "$kind" in
  exo-labpc)
    template=exo-labpc.xml; exo_profile=gaitcast_exo; labpc_profile=gaitcast_labpc; server="" ;;
  discovery-server)
    template=discovery-server.xml; exo_profile=gaitcast_ds_exo; labpc_profile=gaitcast_ds_labpc
    server="fastdds discovery -i 0 -l $labpc_ip -p 11811" ;;
  discovery-server-xml)
    template=discovery-server.xml; exo_profile=gaitcast_ds_exo; labpc_profile=gaitcast_ds_labpc
    server="fastdds discovery -x gaitcast_ds_server@$out/profile.xml" ;;
  *) echo "two_host_test.sh: unknown profile '$kind'" >&2; exit 2 ;;
esac
"$deploy/profiles/render" "$deploy/profiles/$template" -o "$out/profile.xml" \
  -s GAITCAST_EXO_IP=$exo_ip -s GAITCAST_LABPC_IP=$labpc_ip -s GAITCAST_DS_IP=$labpc_ip
export FASTRTPS_DEFAULT_PROFILES_FILE="$out/profile.xml"
export GAITCAST_DDS_DOMAIN=174

args=(--log-dir "$out/logs" --timeout 50 --settle 1)
# Everything crossing the link, for the no-multicast check. Started first, stopped last.
if command -v tcpdump >/dev/null; then
  args+=(--exo-bg "exec tcpdump -i veth-exo -n -U -w '$out/link.pcap' udp")
fi
[ -n "$server" ] && args+=(--labpc-bg "exec $server")

scenario="${GAITCAST_TWO_HOST_SCENARIO:-standin}"
if [ "$scenario" = standin ]; then
  p="'$probe'"
  sub_side=labpc sub_profile=$labpc_profile
  [ "$kind" = discovery-server ] && { sub_side=exo; sub_profile=$exo_profile; }
  args+=(
    --exo "$p pub --profile $exo_profile --topic joint_state --subject exo1 --count 200 --rate 100"
    --exo "$p pub --profile $exo_profile --topic gait_events --subject exo1 --count 50 --rate 50 --linger 2"
    "--$sub_side" "$p sub --profile $sub_profile --topic joint_state --subject exo1 --expect 160 --timeout 40"
    "--$sub_side" "$p sub --profile $sub_profile --topic gait_events --subject exo1 --expect 50 --timeout 40"
  )
else
  # The real services: bridge + estimator on the exoskeleton, prediction + a client on the
  # lab PC. Each command sees FASTRTPS_DEFAULT_PROFILES_FILE, GAITCAST_DDS_DOMAIN,
  # GAITCAST_EXO_PROFILE / GAITCAST_LABPC_PROFILE and the GAITCAST_*_IP addresses.
  export GAITCAST_EXO_PROFILE=$exo_profile GAITCAST_LABPC_PROFILE=$labpc_profile
  : "${GAITCAST_EXO_BG:?set GAITCAST_EXO_BG (bridge + estimator command, see tests/deploy/README.md)}"
  : "${GAITCAST_LABPC_BG:?set GAITCAST_LABPC_BG (prediction service command)}"
  : "${GAITCAST_LABPC_CHECK:?set GAITCAST_LABPC_CHECK (client that exits 0 once events and replies arrived)}"
  args+=(--exo-bg "$GAITCAST_EXO_BG" --labpc-bg "$GAITCAST_LABPC_BG" --labpc "$GAITCAST_LABPC_CHECK")
fi

rc=0
"$deploy/netns-two-hosts" --exo-ip $exo_ip --labpc-ip $labpc_ip "${args[@]}" || rc=$?
[ $rc -eq 77 ] && { echo "SKIP: network namespaces unavailable"; exit 77; }
grep -hE '^(probe|controller):' "$out"/logs/*.log 2>/dev/null || true
[ $rc -eq 0 ] || { echo "FAIL: two-host run with profile $kind failed (logs: $out/logs)"; exit 1; }

if [ -f "$out/link.pcap" ]; then
  total=$(tcpdump -r "$out/link.pcap" -n 2>/dev/null | wc -l)
  multicast=$(tcpdump -r "$out/link.pcap" -n 'ip multicast' 2>/dev/null | wc -l)
  echo "link capture: $total UDP packets, $multicast multicast"
  [ "$total" -gt 0 ] || { echo "FAIL: capture saw no traffic (capture broken?)"; exit 1; }
  [ "$multicast" -eq 0 ] || { echo "FAIL: profile $kind sent multicast across the link"; exit 1; }
fi
echo "PASS: profile $kind delivered samples exo -> $( [ "$kind" = discovery-server ] && echo "exo (discovered through labpc)" || echo labpc ), unicast only"
