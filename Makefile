# Entry points for people. CMake does the real work.
BUILD_DIR ?= build
ASAN_DIR  ?= build-asan
JOBS      ?= $(shell nproc)

SHARED_DIR ?= build-shared
FUZZ_DIR  ?= build-fuzz
FUZZ_SECONDS ?= 60

.PHONY: all setup configure build test demo asan-test shared-check bench fuzz valgrind clean format format-check

all: build

setup:
	@scripts/setup.sh

configure: setup
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release > /dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# The tests include the viewer in a real browser: the set-up also installs Chromium.
test: build
	@scripts/setup.sh --browser
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

demo: build
	@$(BUILD_DIR)/tangle demo

# The libraries built shared (BUILD_SHARED_LIBS), installed into a temporary prefix and used
# from outside the tree: the C++ examples and the Python module (the static build's own check
# is the install_check test of `make test`).
shared-check: setup
	@cmake -S . -B $(SHARED_DIR) -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON -DTANGLE_BUILD_TESTS=OFF \
	  -DTANGLE_BUILD_BENCH=OFF > /dev/null
	@cmake --build $(SHARED_DIR) -j $(JOBS)
	@scripts/install_check.sh $(SHARED_DIR)

# The whole suite once more under AddressSanitizer + UndefinedBehaviorSanitizer (Debug, -O1).
asan-test: setup
	@scripts/setup.sh --browser
	@cmake -S . -B $(ASAN_DIR) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="-O1 -g" \
	  -DTANGLE_SANITIZE=address,undefined -DTANGLE_BUILD_BENCH=OFF > /dev/null
	@cmake --build $(ASAN_DIR) -j $(JOBS)
	@cd $(ASAN_DIR) && ASAN_OPTIONS=detect_leaks=1 ctest --output-on-failure -j $(JOBS) -E '$(ASAN_SKIP)'

# Left out under the sanitizers, run by the Release suite: the long end-to-end plans (5-13
# minutes each under ASan, 13 times slower than Release; CI has 90 minutes for everything) and
# the ones whose outcome depends on a planning time limit, which ASan's slowdown reaches
# (determinism, the viewer in a browser, robot placement). Their code runs under the
# sanitizers all the same: every planning path stays in through a shorter test (a TakeOut and
# a keychain plan end to end, the Panda, changed scenes, the detour, put-down units, the
# validator's whole suite, the server's tests).
ASAN_SKIP ?= ^(RobotPlacement\.(ADeadEnd|ARobotOutOfReach|WhereTheArmsReach).*|Problems/BundledProblem\..*/(coat_hanger_|keychain_take_off|keychain_put_on|ring_card_(center_hook|flip_reinsert|change_hole)).*|OwnTask\.AMeshObjectFromTheDocs.*|ChangedScenes\.(GeneratedGraspsTakeOver|TheOpenHandAtAFirstGrasp).*|PutDown\.AOneArmedRobot.*|Problems/SamePlanTwice\..*|SamePlanTwiceWhenItStalls\..*|SamePlanOnAnyThreads\..*|InProcess\..*|Replan\..*|viewer_browser)$$

bench: build
	@$(BUILD_DIR)/bench/tangle_bench --benchmark_min_time=0.5

# libFuzzer (clang): the scene/problem parser, the roadmap and plan loaders, the robot (URDF/SRDF)
# loader, grasp, key-configuration and class-manifest files, and mesh files (STL, OBJ, COLLADA
# through the loader and one collision query), each for
# FUZZ_SECONDS on its corpus (fuzz/corpus/, grown in $(FUZZ_DIR)/corpus/). A crash stops with
# the input saved as $(FUZZ_DIR)/crash-*; fixed ones are kept in fuzz/regressions/ and
# replayed by the test suite.
fuzz:
	@scripts/setup.sh --fuzz
	@CC=clang CXX=clang++ cmake -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="-O1 -g" \
	  -DTANGLE_SANITIZE=address,undefined,fuzzer-no-link -DTANGLE_WERROR=OFF -DTANGLE_BUILD_TESTS=OFF \
	  -DTANGLE_BUILD_BENCH=OFF -DTANGLE_BUILD_FUZZ=ON > /dev/null
	@cmake --build $(FUZZ_DIR) -j $(JOBS) --target fuzz_scene fuzz_roadmap fuzz_plan fuzz_robot fuzz_grasps fuzz_mesh
	@for t in scene roadmap plan robot grasps mesh; do \
	  mkdir -p $(FUZZ_DIR)/corpus/$$t && \
	  echo "== fuzz_$$t for $(FUZZ_SECONDS) s ==" && \
	  if (cd $(FUZZ_DIR) && ./fuzz/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -max_len=65536 -timeout=10 -rss_limit_mb=4096 \
	        -print_final_stats=1 corpus/$$t ../fuzz/corpus/$$t > fuzz_$$t.log 2>&1); then \
	    grep -E "DONE|stat::number_of_executed_units" $(FUZZ_DIR)/fuzz_$$t.log; \
	  else \
	    grep -E -A12 "ERROR|what\(\)" $(FUZZ_DIR)/fuzz_$$t.log | head -40; echo "fuzz_$$t found a crash: $(FUZZ_DIR)/fuzz_$$t.log"; exit 1; \
	  fi; \
	done

# One full plan under valgrind memcheck (about half a minute): exit 9 on any error or definite leak.
valgrind: build
	@valgrind --error-exitcode=9 --leak-check=full --errors-for-leak-kinds=definite \
	  $(BUILD_DIR)/tangle plan change_hole -o $(BUILD_DIR)/valgrind_plan.json -q

# One clang-format for the whole tree (.clang-format): format rewrites, format-check only says.
format:
	@scripts/setup.sh --format > /dev/null
	@scripts/format.sh

format-check:
	@scripts/setup.sh --format > /dev/null
	@scripts/format.sh --check

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR) $(FUZZ_DIR) $(SHARED_DIR)
