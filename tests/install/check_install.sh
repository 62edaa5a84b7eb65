#!/usr/bin/env bash
# Installs the build into a fresh prefix with `cmake --install`, then configures, builds and runs a tiny consumer
# project against it with find_package(swirl). Usage: check_install.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build="$1" source="$2" work="$3"
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
for f in bin/swirl_sim bin/swirl_world bin/swirl_agent bin/swirl_scenario bin/swirl_audit bin/swirl_report \
         bin/swirl_replay share/swirl/replay_template.html share/swirl/python/swirl_tools/report.py \
         include/swirl/controller.hpp lib/cmake/swirl/swirlConfig.cmake; do
  [ -e "$work/prefix/$f" ] || { echo "FAIL: $f was not installed"; exit 1; }
done
ls "$work"/prefix/lib/python3/dist-packages/swirl*.so > /dev/null || { echo "FAIL: the Python module was not installed"; exit 1; }
cmake -S "$source/tests/install/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/consumer" > "$work/build.log"
"$work/consumer/consumer" "$source/scenarios/paper/case1-swap.yaml"
# The installed programs run from the prefix too.
"$work/prefix/bin/swirl_scenario" check "$source/scenarios/paper/case1-swap.yaml"
PYTHONPATH="$work/prefix/lib/python3/dist-packages" /usr/bin/python3 -c \
  "import swirl; s = swirl.load_scenario('$source/scenarios/paper/case1-swap.yaml'); print('python:', s)"
# The installed report and replay page, on the consumer's own in-process run.
"$work/prefix/bin/swirl_sim" "$source/scenarios/paper/case1-swap.yaml" --out "$work/run" -q
# One command per line: under set -e, a failure on the left of && would not stop the script.
"$work/prefix/bin/swirl_report" -q "$work/run"
test -s "$work/run/report.json"
"$work/prefix/bin/swirl_replay" "$work/run"
test -s "$work/run/replay.html"
"$work/prefix/bin/swirl_audit" "$source/scenarios/paper/case1-swap.yaml" "$work/run"
echo "installed and consumed"
