# Thin wrapper over CMake. `make test` and `make run` do all set-up on a fresh Debian machine.
BUILD ?= build
JOBS ?= $(shell nproc)
PYTHON ?= /usr/bin/python3
PREFIX ?= /usr/local
CMAKE_FLAGS ?=

.PHONY: deps configure build test run bench format tidy clean install

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > /dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The main job: the paper's crafter experiment end to end on its default budget. Run again, it
# resumes a cut-off experiment or, when finished, prints its table again.
RUN_OUT ?= runs/crafter
run: build
	$(BUILD)/lfgen experiment configs/crafter.yaml --out $(RUN_OUT) --jobs $(JOBS)

bench: build
	@for b in $(BUILD)/bench/*_bench; do echo "== $$b"; $$b --benchmark_repetitions=5 --benchmark_report_aggregates_only=true || exit 1; done

format:
	@find src bench python -name '*.h' -o -name '*.cc' | xargs clang-format -i

tidy: configure
	@find src -name '*.cc' ! -name '*_test.cc' | xargs clang-tidy -p $(BUILD) --quiet

install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

clean:
	rm -rf $(BUILD)
