# Thin wrapper over CMake. `make test` and `make run` do all set-up on a fresh Debian machine.
BUILD ?= build
JOBS ?= $(shell nproc)
PYTHON ?= /usr/bin/python3
PREFIX ?= /usr/local
CMAKE_FLAGS ?=

.PHONY: deps configure build test test-asan test-tsan fuzz run check-declared bench format tidy clean install

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > /dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The unit suite under AddressSanitizer and UndefinedBehaviorSanitizer, in its own build folder
# (see docs/guarantees.md). Left out by default: the `pipeline` label (end-to-end
# runs of the CLI, 5-15 minutes each under ASan instead of about one: they test the pipeline's
# outputs, which the unit suite's training, search and resume tests cover under ASan), the
# install check (it links a consumer without the sanitizer flags against the instrumented
# library), and the Python tests (not built: Debian's python3 is not instrumented and would need
# libasan preloaded). ASAN_CTEST_ARGS= runs everything that is built.
ASAN_BUILD ?= build-asan
# alloc_dealloc_mismatch=0: Mesa's software OpenGL (llvmpipe, through libLLVM-15), which MuJoCo's
# offscreen view of the Panda uses, frees with free() memory it allocated with operator new. GCC
# 12's ASan cannot suppress that check for one library (LLVM 20's can), so it is off; every other
# check stays on. tests/sanitizers/lsan.supp: leaks of libraries that keep memory on purpose.
ASAN_RUN_OPTIONS ?= alloc_dealloc_mismatch=0
ASAN_CTEST_ARGS ?= -LE pipeline -E install_and_find_package
test-asan: deps
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLFGEN_SANITIZE=ON \
	  -DLFGEN_BUILD_BENCH=OFF -DLFGEN_BUILD_PYTHON=OFF $(CMAKE_FLAGS) > /dev/null
	@cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS=$(ASAN_RUN_OPTIONS) \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizers/lsan.supp \
	  ctest --output-on-failure -j $(JOBS) $(ASAN_CTEST_ARGS)

# ThreadSanitizer over the tests that run threads: parallel_for, the beam search with two jobs
# (unit test and `lfgen optimize --jobs 2`) and the experiment with two jobs. Only what they need
# is built. A report goes to build-tsan/tsan.PID (the pipeline checks hide the CLI's stderr).
TSAN_BUILD ?= build-tsan
TSAN_TESTS ?= Parallel|SameResultWithOneOrTwoJobs|pipeline_optimize_jobs|pipeline_experiment_jobs
test-tsan: deps
	@cmake -S . -B $(TSAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLFGEN_TSAN=ON \
	  -DLFGEN_BUILD_BENCH=OFF -DLFGEN_BUILD_PYTHON=OFF $(CMAKE_FLAGS) > /dev/null
	@cmake --build $(TSAN_BUILD) -j $(JOBS) --target base_test curriculum_test lfgen_cli
	cd $(TSAN_BUILD) && TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 log_path=$(CURDIR)/$(TSAN_BUILD)/tsan" \
	  ctest --output-on-failure -R '$(TSAN_TESTS)'

# libFuzzer targets (fuzz/), built by clang in their own folder, each run FUZZ_SECONDS.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?=
fuzz: deps
	@cmake -S . -B $(FUZZ_BUILD) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DLFGEN_FUZZ=ON -DLFGEN_WITH_TORCH=OFF -DLFGEN_BUILD_TESTS=OFF -DLFGEN_BUILD_BENCH=OFF \
	  -DLFGEN_BUILD_PYTHON=OFF > /dev/null
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_all
	fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

# The main job: the paper's crafter experiment end to end on its default budget. Run again, it
# resumes a cut-off experiment or, when finished, prints its table again. It builds only what it
# runs, the CLI (not the test suite, the benchmarks or the Python package).
RUN_OUT ?= runs/crafter
run: configure
	@cmake --build $(BUILD) -j $(JOBS) --target lfgen_cli
	$(BUILD)/lfgen experiment configs/crafter.yaml --out $(RUN_OUT) --jobs $(JOBS)

# make run's experiment again with crafter's LF as a declaration (declared_grid): its summary.json
# must equal make run's byte for byte (runs make run first when RUN_OUT has no summary.json).
DECLARED_OUT ?= runs/crafter_declared
check-declared: configure
	@cmake --build $(BUILD) -j $(JOBS) --target lfgen_cli
	scripts/check-declared-run.sh $(BUILD)/lfgen configs/crafter.yaml $(RUN_OUT) $(DECLARED_OUT) \
	  $(JOBS)

bench: build
	@for b in $(BUILD)/bench/*_bench; do echo "== $$b"; $$b --benchmark_repetitions=5 --benchmark_report_aggregates_only=true || exit 1; done

format:
	@find src bench python -name '*.h' -o -name '*.cc' | xargs clang-format -i

tidy: configure
	@find src -name '*.cc' ! -name '*_test.cc' | xargs clang-tidy -p $(BUILD) --quiet

install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD)
