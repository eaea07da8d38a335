# The two commands of README: `make demo` (the main job) and `make test`.
# Both install what they need (scripts/bootstrap) and build first.

BUILD ?= build
JOBS ?= 2
SOCNAV := $(BUILD)/apps/socnav/socnav

.PHONY: demo test build bootstrap bench clean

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

clean:
	rm -rf $(BUILD)
