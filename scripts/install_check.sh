#!/usr/bin/env bash
# Installs a build into a fresh temporary prefix and uses it from outside the source tree: the
# C++ examples (examples/cpp, find_package(tangle)) are configured, built and run against it
# (TakeOut planned and validated; a scene of our own written here, its roadmap built from
# empty), and Debian's Python imports the installed module, plans TakeOut and validates the
# plan. The build may be static or shared (BUILD_SHARED_LIBS).
# Usage: scripts/install_check.sh BUILD_DIR
set -euo pipefail
build="$(cd "$1" && pwd)"
source="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
test -x "$prefix/bin/tangle" && test -f "$prefix/share/tangle/problems/ring_card/takeout.yaml"
test -f "$prefix/include/tangle/manipulation/ManipulationPlanner.h"
test ! -e "$prefix/include/tangle/scene/YamlReader.h"   # an internal header stays out
echo "install_check: installed into a temporary prefix"
cmake -S "$source/examples/cpp" -B "$work/example" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
cmake --build "$work/example" -j 2 > "$work/build.log"
cd "$work"
if compgen -G "$prefix/lib*/libtangle_core.so*" > /dev/null; then
  # A shared library finds <prefix>/share/tangle from its own file.
  env -u TANGLE_DATA_DIR "$work/example/plan_problem" takeout 1
  echo "install_check: the shared libraries found their data in the prefix"
else
  # A static library cannot know where its prefix was moved to: TANGLE_DATA_DIR says it.
  TANGLE_DATA_DIR="$prefix/share/tangle" "$work/example/plan_problem" takeout 1
fi
test -s "$work/takeout.json"
# A scene of the user's own (a ball to take round a block), level 1 from empty.
cat > "$work/own.yaml" <<'YAML'
format: tangle-scene
version: 1
name: ball_round_a_block
reference_frame: block
obstacles:
  - name: block
    fixture: true
    shape: {type: box, size: [0.05, 0.05, 0.05]}
    pose: {position: [0.5, 0.0, 1.0]}
object:
  name: ball
  shape: {type: sphere, radius: 0.01}
poses:
  front: {position: [-0.045, 0.0, 0.0]}
  back: {position: [0.045, 0.0, 0.0]}
YAML
"$work/example/own_scene" "$work/own.yaml" front back 60 1
test -s "$work/roadmap.json"
"$prefix/bin/tangle" problems > /dev/null   # the installed program finds its data beside it
so="$(find "$prefix" -name '_tangle*.so' | head -1)"
if [[ -z "$so" ]]; then
  echo "install_check: passed (this build has no Python module)"
  exit 0
fi
module="$(dirname "$(dirname "$so")")"
env -u TANGLE_DATA_DIR PYTHONPATH="$module" /usr/bin/python3 -c "
import tangle
task = tangle.load('takeout')
assert str(task.problem_file).startswith('$prefix'), task.problem_file
result = tangle.plan(task, seed=1)
assert result.success, result.reason
assert tangle.validate(task, result.plan)['valid']
print('install_check: python from the prefix planned', task.name, 'and the plan is valid')
"
echo "install_check: passed"
