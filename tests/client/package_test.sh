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
for dep in libfastrtps2.9 libstdc++6 fastdds-tools python3; do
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
[ -x "$work/control/postinst" ] || { echo "FAIL: no postinst"; exit 1; }
grep -q "^ExecStart=/usr/bin/gaitcast-estimator " "$work/root/usr/lib/systemd/system/gaitcast-estimator.service" \
  || { echo "FAIL: the packaged unit does not start /usr/bin/gaitcast-estimator"; exit 1; }
env -u GAITCAST_CLIENT_LIBRARY PYTHONPATH="$work/root/usr/lib/python3/dist-packages" \
  python3 -c 'import gaitcast_client as g; assert g.status_name(g.STALE) == "stale"' \
  || { echo "FAIL: the packaged Python module does not load the packaged library"; exit 1; }
echo "PASS: gaitcast and gaitcast-dev .deb: Debian dependencies, contents, units, Python module"
