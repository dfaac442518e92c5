#!/usr/bin/env bash
# Encryption on the wire: with the secure profile, a marker string carried in every sample
# (the subject id) must not appear in any packet captured on loopback; without security (the
# control run, same capture) it must. Discovery is encrypted too: the type name, which only
# endpoint discovery (SEDP) carries, must not be visible. Topic names do appear, but only
# inside the permissions document (<topic>...</topic>), which DDS Security sends in the clear
# during authentication (signed, not encrypted): the test checks that every occurrence is one.
#
#   secure_wire_test.sh PROBE PKI_DIR
# Exit 77 (skipped) without root, tcpdump or unshare. The test runs in its own network namespace
# (private lo, private /dev/shm): on the host's lo, other tests' plaintext traffic from ephemeral
# ports inside this domain's port range was captured too and read as a leak.
set -euo pipefail

if [ "${1:-}" != "--inside" ]; then
  [ "$(id -u)" -eq 0 ] || { echo "SKIP: capturing on lo needs root"; exit 77; }
  for tool in tcpdump unshare ip; do
    command -v "$tool" >/dev/null || { echo "SKIP: $tool not found"; exit 77; }
  done
  exec unshare -nm "$0" --inside "$@"
fi
shift
mount --make-rprivate /
mount -t tmpfs tmpfs /dev/shm
ip link set lo up

probe="$1"
pki="$2"

domain=179
# Fast DDS ports of this domain: 7400 + 250 * domain + offsets < 250.
lo_port=$((7400 + 250 * domain))
hi_port=$((lo_port + 249))
marker="WIREMARK$$"
tmp="$(mktemp -d)"
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT

# run NAME FILE SUB_PROFILE PUB_PROFILE: one capture + subscriber + publisher round, leaving
# $tmp/NAME.pcap. FILE "" = no profile file (the probe's loopback QoS).
run() {
  local name="$1" file="$2" subp="$3" pubp="$4"
  local sub_args=() pub_args=()
  if [ -n "$file" ]; then
    sub_args=(--profiles-file "$file" --profile "$subp")
    pub_args=(--profiles-file "$file" --profile "$pubp")
  fi
  tcpdump -i lo -n -U -w "$tmp/$name.pcap" "udp portrange $lo_port-$hi_port" 2>"$tmp/$name.tcpdump" &
  local cap=$!
  pids+=("$cap")
  # tcpdump says "listening on lo" once its capture is open.
  local deadline=$((SECONDS + 10))
  until grep -q "listening on" "$tmp/$name.tcpdump" 2>/dev/null; do
    [ "$SECONDS" -lt "$deadline" ] || { echo "FAIL: tcpdump did not start"; cat "$tmp/$name.tcpdump"; exit 1; }
    kill -0 "$cap" 2>/dev/null || { echo "FAIL: tcpdump exited"; cat "$tmp/$name.tcpdump"; exit 1; }
    sleep 0.05
  done
  "$probe" sub --domain $domain "${sub_args[@]}" --topic gait_events --subject "$marker" \
    --expect 20 --timeout 30 >"$tmp/$name.sub" 2>&1 &
  local sub=$!
  "$probe" pub --domain $domain "${pub_args[@]}" --topic gait_events --subject "$marker" \
    --count 20 --rate 50 >"$tmp/$name.pub" 2>&1
  wait "$sub" || { echo "FAIL: $name: subscriber did not get the samples"; cat "$tmp/$name.sub"; exit 1; }
  kill -INT "$cap"; wait "$cap" 2>/dev/null || true
  pids=()
}

run secure "$pki/profiles/secure.xml" gaitcast_secure_controller-1 gaitcast_secure_prediction
# Control: the same exchange with the loopback QoS and no security.
run plain "" "" ""

count() { tcpdump -r "$tmp/$1.pcap" -A -n 2>/dev/null | grep -c "$2" || true; }
packets() { tcpdump -r "$tmp/$1.pcap" -n 2>/dev/null | wc -l; }
sp=$(packets secure); pp=$(packets plain)
sm=$(count secure "$marker"); pm=$(count plain "$marker")
st=$(count secure "gaitcast::msg::GaitEvents"); pt=$(count plain "gaitcast::msg::GaitEvents")
topics=$(count secure "gaitcast/gait_events"); in_permissions=$(count secure "<topic>gaitcast/gait_events")
echo "secure: $sp packets, marker in $sm, type name in $st, topic name in $topics ($in_permissions in permissions)"
echo "plain:  $pp packets, marker in $pm, type name in $pt"
[ "$pm" -gt 0 ] && [ "$pt" -gt 0 ] || { echo "FAIL: the control capture does not show the plaintext (capture broken?)"; exit 1; }
[ "$sp" -gt 0 ] || { echo "FAIL: nothing captured in the secure run"; exit 1; }
[ "$sm" -eq 0 ] || { echo "FAIL: sample contents visible on the wire under the secure profile"; exit 1; }
[ "$st" -eq 0 ] || { echo "FAIL: endpoint discovery (type name) visible under the secure profile"; exit 1; }
[ "$topics" -eq "$in_permissions" ] || { echo "FAIL: topic name visible outside the permissions document"; exit 1; }
echo "PASS: secure profile encrypts samples and discovery"
