# Entry points for people. CMake does the real work.
BUILD_DIR ?= build
ASAN_DIR  ?= build-asan
JOBS      ?= $(shell nproc)

.PHONY: all setup configure build test demo asan-test bench clean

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

# The whole suite once more under AddressSanitizer + UndefinedBehaviorSanitizer (Debug, -O1).
asan-test: setup
	@scripts/setup.sh --browser
	@cmake -S . -B $(ASAN_DIR) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="-O1 -g" \
	  -DTANGLE_SANITIZE=address,undefined -DTANGLE_BUILD_BENCH=OFF > /dev/null
	@cmake --build $(ASAN_DIR) -j $(JOBS)
	@cd $(ASAN_DIR) && ASAN_OPTIONS=detect_leaks=1 ctest --output-on-failure -j $(JOBS)

bench: build
	@$(BUILD_DIR)/bench/tangle_bench --benchmark_min_time=0.5

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR)
