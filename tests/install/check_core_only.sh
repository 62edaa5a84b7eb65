#!/usr/bin/env bash
# The core builds alone: configures swirl with -DSWIRL_CORE_ONLY=ON while CMake is forbidden to find Fast DDS,
# Fast CDR, FCL, Cyclone DDS and Google Benchmark, checks that no compile command has their headers on its include
# path, builds and installs it, then builds the consumer project against that install and runs what it installed.
# Usage: check_core_only.sh SOURCE_DIR WORK_DIR
set -euo pipefail
source="$1" work="$2"
rm -rf "$work" && mkdir -p "$work"
cmake -S "$source" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSWIRL_CORE_ONLY=ON \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_fastrtps=ON -DCMAKE_DISABLE_FIND_PACKAGE_fastcdr=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_fcl=ON -DCMAKE_DISABLE_FIND_PACKAGE_CycloneDDS=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON > "$work/configure.log"
if grep -E -o -- '(-I|-isystem )[^ ]*(fastdds|fastrtps|fastcdr|fcl|ccd|ddsc|CycloneDDS)[^ ]*' "$work/build/compile_commands.json"; then
  echo "FAIL: a core-only compile command has a DDS or FCL include path"
  exit 1
fi
cmake --build "$work/build" -j 2 > "$work/build.log"
for t in swirl_sim swirl_scenario swirl_campaign; do
  [ -x "$work/build/world/$t" ] || { echo "FAIL: $t was not built"; exit 1; }
done
for t in swirl_world swirl_agent; do
  if [ -e "$work/build/world/$t" ] || [ -e "$work/build/agent/$t" ]; then echo "FAIL: $t was built"; exit 1; fi
done
cmake --install "$work/build" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$source/tests/install/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/consumer-configure.log"
cmake --build "$work/consumer" > "$work/consumer-build.log"
"$work/consumer/consumer" "$source/scenarios/paper/case1-swap.yaml"
"$work/prefix/bin/swirl_sim" "$source/scenarios/paper/case1-swap.yaml" --out "$work/run" -q
grep -q '"complete": true' "$work/run/summary.json"
PYTHONPATH="$work/prefix/lib/python3/dist-packages" /usr/bin/python3 -c \
  "import swirl; s = swirl.load_scenario('$source/scenarios/paper/case1-swap.yaml'); print('python:', s)"
echo "the core built alone, installed and consumed"
