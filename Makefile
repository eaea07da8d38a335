# The two commands of README: `make demo` (the main job) and `make test`.
# Both install what they need (scripts/bootstrap) and build first.

BUILD ?= build
JOBS ?= 2
SOCNAV := $(BUILD)/apps/socnav/socnav

FUZZ_SECONDS ?= 600
FUZZ_TARGETS := yaml_fuzz sectioned_file_fuzz json_fuzz dataset_fuzz

.PHONY: demo test build bootstrap bench fuzz sanitize clean

bootstrap:
	@scripts/bootstrap

build: bootstrap
	@mkdir -p $(BUILD)
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo > $(BUILD)/configure.log 2>&1 \
	  || { cat $(BUILD)/configure.log; exit 1; }
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

demo: build
	@$(SOCNAV) pipeline --preset quick --out runs/quick

bench: build
	@cmake --build $(BUILD) -j $(JOBS) --target benchmarks
	@$(BUILD)/bench/sim_bench
	@$(BUILD)/bench/sensor_bench
	@$(BUILD)/bench/collect_bench
	@$(BUILD)/bench/learn_bench
	@$(BUILD)/bench/rollout_bench
	@$(BUILD)/bench/trpo_bench
	@taskset -c 0 $(BUILD)/bench/deploy_bench
	@$(BUILD)/bench/view_bench

# libFuzzer with ASan and UBSan (Debian's clang), FUZZ_SECONDS per target (docs/benchmarks.md)
fuzz:
	@scripts/bootstrap --fuzz
	@mkdir -p build-fuzz
	@cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
	  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined" \
	  -DSOCNAV_BUILD_FUZZ=ON -DSOCNAV_BUILD_TESTS=OFF -DSOCNAV_BUILD_BENCH=OFF -DSOCNAV_BUILD_ROS=OFF \
	  -DSOCNAV_BUILD_PYTHON=OFF -DSOCNAV_BUILD_MPI=OFF > build-fuzz/configure.log 2>&1 \
	  || { cat build-fuzz/configure.log; exit 1; }
	@cmake --build build-fuzz -j $(JOBS) --target $(FUZZ_TARGETS)
	@fuzz/run.sh build-fuzz $(FUZZ_SECONDS) $(FUZZ_TARGETS)

# the whole test suite built with AddressSanitizer and UndefinedBehaviorSanitizer (g++); any
# report fails its test (docs/benchmarks.md). The Python module is left out: python3 itself
# is not built with ASan. The instrumentation makes gcc warn of uninitialised values inside
# LibTorch's headers that are not, which the warnings-as-errors build would stop on.
SANITIZE_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer \
  -Wno-maybe-uninitialized
sanitize: bootstrap
	@mkdir -p build-sanitize
	@cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS)" \
	  -DCMAKE_EXE_LINKER_FLAGS="$(SANITIZE_FLAGS)" -DCMAKE_SHARED_LINKER_FLAGS="$(SANITIZE_FLAGS)" \
	  -DSOCNAV_BUILD_BENCH=OFF -DSOCNAV_BUILD_PYTHON=OFF -DSOCNAV_TEST_TIMEOUT_S=3000 \
	  > build-sanitize/configure.log 2>&1 \
	  || { cat build-sanitize/configure.log; exit 1; }
	@cmake --build build-sanitize -j $(JOBS)
	@cd build-sanitize && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/fuzz/lsan.supp ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD) build-fuzz build-sanitize
