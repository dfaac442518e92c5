#!/usr/bin/env bash
# ctest deploy_package_systemd: the runtime .deb (built by client_package) installed with dpkg
# into a throw-away copy of this host, then its services run as their installed units say.
# Inside `unshare -nm` (no network but a private loopback, a private /dev/shm), /etc, /usr and
# /var are overlays whose writes go to a tmpfs, and /run is empty (no systemd running, as in a
# container or chroot): nothing is installed on the real host. Checked:
#   1. dpkg -i: postinst made the gaitcast user, /var/lib/gaitcast, the dashboard's token (0600)
#      and the enable links of gaitcast.target, gaitcast-model.path and the four local services
#      (not the discovery server); the conffiles are registered
#   2. systemd-analyze verify of the installed units at their real paths (ExecStart must exist)
#   3. without the model the three units that need it are skipped (ConditionPathExists)
#   4. the model copied to /var/lib/gaitcast: every unit gaitcast.target wants is started from
#      its ExecStart/EnvironmentFile as user gaitcast (run_units.py; the controller runs as root,
#      another user than the services', as an operator's would); the installed example
#      controller (Python, with /etc/gaitcast/gaitcast.env) gets >= 20 events and a horizon
#      reply for the synthetic subject synth01; the dashboard runs at Nice=10, answers
#      401 without the token and lists synth01 with it; every service stops cleanly on SIGTERM
#   5. dpkg -r keeps the conffiles and masks the units; dpkg -P removes /etc/gaitcast and the links
# Exit 77 (skipped) when not root or without dpkg-deb / systemd-analyze.
#
#   package_systemd_test.sh DEB_DIR MODEL WORK_DIR
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [ "${1:-}" != --inside ]; then
  [ "$(id -u)" = 0 ] || { echo "SKIP: needs root (mount namespaces)"; exit 77; }
  for tool in dpkg unshare systemd-analyze setpriv curl; do
    command -v "$tool" >/dev/null || { echo "SKIP: $tool not found"; exit 77; }
  done
  deb="$(ls "$1"/gaitcast_*.deb 2>/dev/null | head -n 1)"
  [ -n "$deb" ] || { echo "FAIL: no gaitcast_*.deb in $1 (client_package builds it)"; exit 1; }
  [ -s "$2" ] || { echo "FAIL: no model $2"; exit 1; }
  rm -rf "$3" && mkdir -p "$3/logs" "$3/overlay"
  exec unshare -nm "$0" --inside "$deb" "$2" "$3"
fi
deb="$2"; model="$3"; work="$4"; logs="$work/logs"
fail() { echo "FAIL: $*"; exit 1; }

# --- a throw-away host: every write under /etc, /usr, /var goes to a tmpfs ----------------
mount --make-rprivate /
mount -t tmpfs tmpfs /dev/shm
ip link set lo up
mount -t tmpfs tmpfs "$work/overlay"
for d in etc usr var; do
  mkdir -p "$work/overlay/$d/upper" "$work/overlay/$d/work"
  mount -t overlay overlay -o "lowerdir=/$d,upperdir=$work/overlay/$d/upper,workdir=$work/overlay/$d/work" "/$d"
done
mount -t tmpfs tmpfs /run
[ ! -d /run/systemd/system ] || fail "/run/systemd/system exists: the no-systemd case is not what is tested"
! getent passwd gaitcast >/dev/null || fail "a gaitcast user exists before the install"

# --- 1. the install and what postinst did --------------------------------------------------
dpkg -i "$deb" >"$logs/dpkg-install.log" 2>&1 || { cat "$logs/dpkg-install.log"; fail "dpkg -i $(basename "$deb")"; }
echo "installed $(basename "$deb")"
getent passwd gaitcast >/dev/null || fail "postinst made no gaitcast user"
[ -d /var/lib/gaitcast ] || fail "postinst made no /var/lib/gaitcast"
token_env=/etc/gaitcast/gaitcast-dashboard.env
[ "$(stat -c %a "$token_env")" = 600 ] || fail "$token_env missing or not mode 0600"
token="$(sed -n 's/^GAITCAST_DASHBOARD_TOKEN=//p' "$token_env")"
[ "${#token}" -ge 32 ] || fail "no token of >= 32 characters in $token_env"
wants=/etc/systemd/system/gaitcast.target.wants
for link in multi-user.target.wants/gaitcast.target paths.target.wants/gaitcast-model.path \
            gaitcast.target.wants/gaitcast-encoder-bridge.service gaitcast.target.wants/gaitcast-estimator.service \
            gaitcast.target.wants/gaitcast-prediction.service gaitcast.target.wants/gaitcast-dashboard.service; do
  [ -L "/etc/systemd/system/$link" ] || fail "postinst did not enable $link"
done
[ ! -e "$wants/gaitcast-discovery-server.service" ] || fail "the discovery server is enabled (not in the local profile)"
conffiles="$(dpkg-query -W -f '${Conffiles}' gaitcast)"
for f in /etc/gaitcast/gaitcast.env /etc/gaitcast/local/estimator.json /etc/gaitcast/local/dashboard.json; do
  grep -q " $f " <<<"$conffiles" || fail "$f is not a registered conffile"
done
echo "postinst: user gaitcast, /var/lib/gaitcast, token 0600, enabled: $(ls "$wants" | tr '\n' ' ')"

# --- 2. systemd-analyze verify, real paths -------------------------------------------------
units=(/usr/lib/systemd/system/gaitcast*.service /usr/lib/systemd/system/gaitcast*.target /usr/lib/systemd/system/gaitcast*.path)
out="$(SYSTEMD_LOG_LEVEL=notice systemd-analyze verify "${units[@]}" 2>&1 || true)"
bad="$(grep -E '/usr/lib/systemd/system/gaitcast|^gaitcast' <<<"$out" || true)"
[ -z "$bad" ] || { echo "$bad"; fail "systemd-analyze verify complains about the installed units"; }
echo "systemd-analyze verify: ${#units[@]} installed units, no complaint"

# --- 3. no model yet: the units that need it wait ------------------------------------------
mapfile -t services < <(ls "$wants")
python3 "$here/run_units.py" --conditions "${services[@]}" >"$logs/conditions.txt"
for s in gaitcast-estimator.service gaitcast-prediction.service gaitcast-dashboard.service; do
  grep -q "^$s skipped: ConditionPathExists=/var/lib/gaitcast/model.json" "$logs/conditions.txt" \
    || { cat "$logs/conditions.txt"; fail "$s would start without the model"; }
done

# --- 4. copy the model: everything runs ----------------------------------------------------
install -m 0644 "$model" /var/lib/gaitcast/model.json
python3 "$here/run_units.py" --run "$logs/ready" "${services[@]}" >"$logs/run_units.log" 2>&1 &
runner=$!
trap 'kill "$runner" 2>/dev/null || true; wait "$runner" 2>/dev/null || true' EXIT
for _ in $(seq 300); do [ -e "$logs/ready" ] || ! kill -0 "$runner" 2>/dev/null && break; sleep 0.1; done
[ -e "$logs/ready" ] || { cat "$logs/run_units.log"; fail "the units did not start"; }
[ "$(wc -l <"$logs/ready")" = 4 ] || { cat "$logs/ready" "$logs/run_units.log"; fail "not all four units started"; }
echo "started as the units say: $(cut -d' ' -f1 "$logs/ready" | tr '\n' ' ')"
for s in "${services[@]}"; do
  pid="$(awk -v s="$s" '$1 == s {print $2}' "$logs/ready")"
  [ "$(stat -c %U "/proc/$pid")" = gaitcast ] || fail "$s does not run as user gaitcast"
done
dash_pid="$(awk '$1 == "gaitcast-dashboard.service" {print $2}' "$logs/ready")"
[ "$(ps -o ni= -p "$dash_pid" | tr -d ' ')" = 10 ] || fail "the dashboard does not run at its unit's Nice=10"
# CPUWeight= (emulated as the autogroup's nice, run_units.py) is what ranks units against each
# other: the dashboard below every service.
if [ -r "/proc/$dash_pid/autogroup" ]; then
  group_nice() { sed -n 's/.* nice \(-\{0,1\}[0-9]*\)$/\1/p' "/proc/$1/autogroup"; }
  dash_group="$(group_nice "$dash_pid")"
  for s in gaitcast-estimator.service gaitcast-prediction.service gaitcast-encoder-bridge.service; do
    pid="$(awk -v s="$s" '$1 == s {print $2}' "$logs/ready")"
    [ -n "$pid" ] || continue
    [ "$(group_nice "$pid")" -lt "$dash_group" ] \
      || fail "$s (autogroup $(cat "/proc/$pid/autogroup")) is not weighted above the dashboard ($(cat "/proc/$dash_pid/autogroup"))"
  done
fi
# A user of this host: the package's environment file and its example controller, with a
# Debian PATH (its "#!/usr/bin/env python3" is Debian's python3, whatever this shell's is).
(set -a && . /etc/gaitcast/gaitcast.env && set +a && export PATH=/usr/sbin:/usr/bin:/sbin:/bin &&
 timeout 60 /usr/share/gaitcast/examples/controller_example.py synth01 20 40) >"$logs/controller.log" 2>&1 \
  || { tail -n 5 "$logs/controller.log"; cat "$logs/run_units.log"; fail "the installed controller example got no events/reply"; }
tail -n 1 "$logs/controller.log"
url=http://127.0.0.1:8090/api/subjects
code="$(curl -s -o /dev/null -w '%{http_code}' "$url")"
[ "$code" = 401 ] || fail "dashboard without the token answered $code, not 401"
for _ in $(seq 100); do
  curl -sf -H "Authorization: Bearer $token" "$url" >"$logs/subjects.json" 2>/dev/null && grep -q '"synth01"' "$logs/subjects.json" && break
  sleep 0.1
done
grep -q '"synth01"' "$logs/subjects.json" || fail "dashboard does not list synth01: $(cat "$logs/subjects.json")"
echo "dashboard: 401 without the token, synth01 listed with it"
kill -TERM "$runner"
rc=0; wait "$runner" || rc=$?
trap - EXIT
[ "$rc" = 0 ] || { cat "$logs/run_units.log"; fail "a service did not run or stop cleanly"; }

# --- 5. remove and purge -------------------------------------------------------------------
dpkg -r gaitcast >"$logs/dpkg-remove.log" 2>&1 || { cat "$logs/dpkg-remove.log"; fail "dpkg -r"; }
[ ! -e /usr/bin/gaitcast-estimator ] || fail "dpkg -r left /usr/bin/gaitcast-estimator"
[ -f /etc/gaitcast/gaitcast.env ] || fail "dpkg -r removed the conffile /etc/gaitcast/gaitcast.env"
[ "$(readlink /etc/systemd/system/gaitcast-estimator.service)" = /dev/null ] || fail "dpkg -r did not mask the units"
dpkg -P gaitcast >"$logs/dpkg-purge.log" 2>&1 || { cat "$logs/dpkg-purge.log"; fail "dpkg -P"; }
[ ! -e /etc/gaitcast ] || fail "dpkg -P left /etc/gaitcast: $(find /etc/gaitcast)"
left="$(find /etc/systemd/system -name 'gaitcast*')"
[ -z "$left" ] || fail "dpkg -P left unit links: $left"
echo "PASS: dpkg -i, postinst, verify, the units wait for the model and then run, events, dashboard, remove, purge"
