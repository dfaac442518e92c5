#!/usr/bin/env bash
# ctest client_package: `cpack -G DEB` of this build into a fresh folder, then the two packages'
# metadata and contents: Debian dependencies only (dpkg-shlibdeps' libfastrtps, libstdc++, ...),
# the files each one must hold, the units naming /usr/bin, and the unpacked Python module
# finding the unpacked library by its relative path. Nothing is installed on this machine.
#
#   package_test.sh BUILD_DIR WORK_DIR
set -euo pipefail
build="$1"; work="$2"
command -v dpkg-deb >/dev/null && command -v dpkg-shlibdeps >/dev/null \
  || { echo "SKIP: dpkg-deb / dpkg-shlibdeps missing (dpkg-dev)"; exit 77; }
rm -rf "$work"
mkdir -p "$work"
cpack --config "$build/CPackConfig.cmake" -G DEB -B "$work" >"$work/cpack.log" 2>&1 || { cat "$work/cpack.log"; exit 1; }
runtime="$(ls "$work"/gaitcast_*.deb)"; dev="$(ls "$work"/gaitcast-dev_*.deb)"
echo "built $(basename "$runtime") ($(du -k "$runtime" | cut -f1) kB), $(basename "$dev") ($(du -k "$dev" | cut -f1) kB)"
depends="$(dpkg-deb -f "$runtime" Depends)"
echo "gaitcast Depends: $depends"
echo "gaitcast-dev Depends: $(dpkg-deb -f "$dev" Depends)"
for dep in libfastrtps2.9 libstdc++6 fastdds-tools python3 adduser libjs-chart.js; do
  grep -q "$dep" <<<"$depends" || { echo "FAIL: gaitcast does not depend on $dep"; exit 1; }
done
for deb in "$runtime" "$dev"; do  # every dependency must be a package apt knows
  for dep in $(dpkg-deb -f "$deb" Depends | tr ',' '\n' | sed 's/(.*)//; s/|.*//' | tr -d ' '); do
    [ "$dep" = gaitcast ] && continue
    apt-cache show "$dep" >/dev/null 2>&1 || { echo "FAIL: $dep is not a Debian package here"; exit 1; }
  done
done
dpkg-deb -c "$runtime" | awk '{print $6}' >"$work/runtime.files"
dpkg-deb -c "$dev" | awk '{print $6}' >"$work/dev.files"
for f in ./usr/bin/gaitcast ./usr/bin/gaitcast-estimator ./usr/bin/gaitcast-prediction ./usr/bin/gaitcast-encoder-bridge \
         ./usr/bin/gaitcast-controller-example ./usr/lib/libgaitcast_client.so.0 \
         ./usr/lib/python3/dist-packages/gaitcast_client.py ./usr/lib/systemd/system/gaitcast-estimator.service \
         ./usr/lib/systemd/system/gaitcast-dashboard.service ./usr/lib/systemd/system/gaitcast-model.path \
         ./usr/lib/systemd/system/gaitcast.target ./usr/bin/gaitcast-dashboard \
         ./usr/lib/sysusers.d/gaitcast.conf ./usr/share/gaitcast/profiles/local.xml; do
  grep -qxF "$f" "$work/runtime.files" || { echo "FAIL: $f not in gaitcast"; exit 1; }
done
for f in ./usr/include/gaitcast/client.hpp ./usr/include/gaitcast/client.h ./usr/lib/cmake/gaitcast/gaitcastConfig.cmake \
         ./usr/lib/libgaitcast_estimation.a ./usr/include/gaitcast/estimation/estimator.hpp; do
  grep -qxF "$f" "$work/dev.files" || { echo "FAIL: $f not in gaitcast-dev"; exit 1; }
done
mkdir "$work/root"
dpkg-deb -x "$runtime" "$work/root"
dpkg-deb -e "$runtime" "$work/control"
for script in postinst prerm postrm; do
  [ -x "$work/control/$script" ] || { echo "FAIL: no executable $script"; exit 1; }
  sh -n "$work/control/$script" || { echo "FAIL: $script is not valid sh"; exit 1; }
done
grep -q "deb-systemd-helper enable" "$work/control/postinst" || { echo "FAIL: postinst enables no unit"; exit 1; }
# The conffiles are exactly the package's files under /etc (the local profile's defaults).
sed 's|^|.|' "$work/control/conffiles" | sort >"$work/conffiles.listed"
grep '^\./etc/.*[^/]$' "$work/runtime.files" | sort >"$work/conffiles.shipped"
diff -u "$work/conffiles.shipped" "$work/conffiles.listed" || { echo "FAIL: conffiles differ from ./etc"; exit 1; }
[ -s "$work/conffiles.listed" ] || { echo "FAIL: no conffiles"; exit 1; }
# Every unit starts a binary of the package (or fastdds), and the environment file names files
# and folders of the package: profiles file, and every config a unit passes with --config.
set -a; . "$work/root/etc/gaitcast/gaitcast.env"; set +a
[ -f "$work/root$FASTRTPS_DEFAULT_PROFILES_FILE" ] || { echo "FAIL: gaitcast.env names $FASTRTPS_DEFAULT_PROFILES_FILE, not in the package"; exit 1; }
grep -q "profile_name=\"$GAITCAST_DDS_PROFILE\"" "$work/root$FASTRTPS_DEFAULT_PROFILES_FILE" \
  || { echo "FAIL: $GAITCAST_DDS_PROFILE is not a profile of $FASTRTPS_DEFAULT_PROFILES_FILE"; exit 1; }
for unit in "$work"/root/usr/lib/systemd/system/gaitcast-*.service; do
  exe="$(sed -n 's/^ExecStart=\([^ ]*\).*/\1/p' "$unit")"
  [ -x "$work/root$exe" ] || [ "$exe" = /usr/bin/fastdds ] || { echo "FAIL: $(basename "$unit") starts $exe, not in the package"; exit 1; }
  config="$(sed -n 's/^ExecStart=.*--config \${GAITCAST_CONFIG_DIR}\/\([^ ]*\).*/\1/p' "$unit")"
  [ -z "$config" ] || [ "$(basename "$unit")" = gaitcast-discovery-server.service ] || [ -f "$work/root$GAITCAST_CONFIG_DIR/$config" ] \
    || { echo "FAIL: $(basename "$unit") reads $GAITCAST_CONFIG_DIR/$config, not in the package"; exit 1; }
done
env -u GAITCAST_CLIENT_LIBRARY PYTHONPATH="$work/root/usr/lib/python3/dist-packages" \
  python3 -c 'import gaitcast_client as g; assert g.status_name(g.STALE) == "stale"' \
  || { echo "FAIL: the packaged Python module does not load the packaged library"; exit 1; }
echo "PASS: gaitcast and gaitcast-dev .deb: Debian dependencies, contents, units, conffiles, env, maintainer scripts, Python module"
