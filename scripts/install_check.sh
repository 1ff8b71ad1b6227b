#!/usr/bin/env bash
# Installs a build into a fresh temporary prefix and uses it from outside the source tree: the
# C++ example (examples/cpp, find_package(tangle)) is configured, built and run against it, and
# Debian's Python imports the installed module, plans TakeOut and validates the plan.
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
# A static library cannot know where its prefix was moved to: TANGLE_DATA_DIR says it.
TANGLE_DATA_DIR="$prefix/share/tangle" "$work/example/plan_problem" takeout 1
test -s "$work/takeout.json"
"$prefix/bin/tangle" problems > /dev/null   # the installed program finds its data beside it
module="$(dirname "$(dirname "$(find "$prefix" -name '_tangle*.so' | head -1)")")"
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
