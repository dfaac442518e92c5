#!/usr/bin/env bash
# ctest client_install: `cmake --install` into a fresh prefix, then an out-of-tree consumer
# (consumer/: find_package(gaitcast), 3 lines of CMake per program) built against it, and the
# installed services with the C++, C and Python consumers run against them (domain 123, no
# profile: loopback-only QoS). Every process it starts is ended by pid.
#
#   install_consumer_test.sh BUILD_DIR CONSUMER_SRC WORK_DIR MODEL C_COMPILER CXX_COMPILER [SANITIZER_FLAGS [LAUNCHER]]
# LAUNCHER: the build's compiler launcher (ccache), which makes the consumer's rebuild cheap.
# With SANITIZER_FLAGS (sanitizer builds) the consumers are compiled with them too and the
# Python run is skipped (the interpreter would need the sanitizer runtime preloaded).
set -euo pipefail
build="$1"; src="$2"; work="$3"; model="$4"; cc="$5"; cxx="$6"; san="${7:-}"; launcher="${8:-}"
[ -s "$model" ] || { echo "FAIL: $model missing (fixture system_model)"; exit 1; }
unset GAITCAST_DDS_PROFILE FASTRTPS_DEFAULT_PROFILES_FILE GAITCAST_DDS_TRANSPORTS
export GAITCAST_DDS_DOMAIN=123
domain=123
rm -rf "$work"
mkdir -p "$work"
prefix="$work/prefix"
t0=$(date +%s%N)
ms() { echo $(( ($(date +%s%N) - t0) / 1000000 )); }

cmake --install "$build" --prefix "$prefix" >"$work/install.log" 2>&1 || { cat "$work/install.log"; exit 1; }
pydir="$(dirname "$(find "$prefix" -name gaitcast_client.py | head -n 1)")"
for f in include/gaitcast/client.hpp include/gaitcast/client.h include/gaitcast/estimation/estimator.hpp \
         bin/gaitcast-estimator bin/gaitcast-prediction bin/gaitcast-encoder-bridge bin/gaitcast-controller-example \
         share/gaitcast/profiles/local.xml lib/systemd/system/gaitcast-estimator.service; do
  [ -e "$prefix/$f" ] || { echo "FAIL: $f not installed"; exit 1; }
done
[ -f "$pydir/gaitcast_client.py" ] || { echo "FAIL: gaitcast_client.py not installed"; exit 1; }
grep -q "ExecStart=$prefix/bin/gaitcast-estimator" "$prefix/lib/systemd/system/gaitcast-estimator.service" \
  || { echo "FAIL: the installed unit does not name $prefix/bin"; exit 1; }
echo "installed in $(ms) ms"

link_san="$san"
# clang links UBSan's C++ runtime (which the library needs) into C links only when told, and
# that runtime needs libstdc++.
if [ -n "$san" ] && "$cc" --version 2>/dev/null | grep -q clang; then
  link_san="$san -fsanitize-link-c++-runtime -lstdc++"
fi
cmake -S "$src" -B "$work/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_C_COMPILER_LAUNCHER="$launcher" -DCMAKE_CXX_COMPILER_LAUNCHER="$launcher" \
  -DCMAKE_C_FLAGS="$san" -DCMAKE_CXX_FLAGS="$san" -DCMAKE_EXE_LINKER_FLAGS="$link_san" >"$work/configure.log" 2>&1 \
  || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" -j2 >"$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
echo "consumer configured and built in $(ms) ms"
"$work/build/consumer_core" "$model"

pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 100); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2>/dev/null || true
  done
}
trap cleanup EXIT
"$prefix/bin/gaitcast-prediction" --model "$model" --domain $domain >"$work/prediction.log" 2>&1 & pids+=($!)
"$prefix/bin/gaitcast-estimator" --model "$model" --domain $domain >"$work/estimator.log" 2>&1 & pids+=($!)
"$prefix/bin/gaitcast-encoder-bridge" --domain $domain --duration 60 >"$work/bridge.log" 2>&1 & pids+=($!)

run() {  # NAME COMMAND...: must print its line and exit 0 within 30 s
  local name="$1"; shift
  if ! timeout 30 "$@" >"$work/$name.log" 2>&1; then
    echo "FAIL: $name"; cat "$work/$name.log"; tail -n 5 "$work"/*.log; exit 1
  fi
  echo "$(tail -n 1 "$work/$name.log")  [$(ms) ms]"
}
run consumer_cpp "$work/build/consumer_cpp" synth01 $domain
run consumer_c "$work/build/consumer_c" synth01 $domain
if [ -z "$san" ]; then
  run consumer_py env PYTHONPATH="$pydir" python3 "$src/consumer.py" synth01 $domain
  # The installed examples: Python (events through a callback, service health) and C.
  run example_py env PYTHONPATH="$pydir" python3 "$prefix/share/gaitcast/examples/controller_example.py" synth01 20 20
else
  echo "python consumer skipped: sanitizer build ($san)"
fi
run example_c "$prefix/bin/gaitcast-controller-example-c" synth01 20 20
echo "PASS: installed prefix, out-of-tree consumer (C++, C, Python) against the installed services"
