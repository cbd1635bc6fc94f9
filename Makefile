# ph15: PHANToM Premium 1.5A impedance control + NDOB toolchain.
# `make` is the main job; `make test` runs every test (what CI runs). `make help` lists targets.

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: all help setup derive derive-check build verify test ctest sanitize bench lint clean \
	sim sim-quick firmware install package-test adapters soak coverage fuzz

all: setup derive-check build verify sim ## main job: set up, check generated/, build, proofs, the paper's simulations

help: ## list the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  %-14s %s\n", $$1, $$2}'

setup: $(STAMP) ## create .venv and install the project with its dev extras

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev]'
	touch $@

derive: setup ## regenerate generated/ from params/ and derive/
	$(PY) -m derive generate

derive-check: setup ## fail with a diff if generated/ is stale
	$(PY) -m derive check

BUILD := build
RUNTIME_BUILD := $(BUILD)/runtime

build: setup ## build the C runtime (static + shared, double + float) and its tests
	cmake -S runtime -B $(RUNTIME_BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null
	cmake --build $(RUNTIME_BUILD) -j2
	cmake -S sim -B $(BUILD)/sim -DCMAKE_BUILD_TYPE=Release >/dev/null
	cmake --build $(BUILD)/sim -j2

ctest: build ## the C tests (cmocka) only
	cd $(RUNTIME_BUILD) && ctest --output-on-failure

SAN_BUILD := $(BUILD)/runtime-san
sanitize: ## the C tests once more under ASan + UBSan (float-divide-by-zero, float-cast-overflow)
	cmake -S runtime -B $(SAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DPH15_SANITIZE=ON >/dev/null
	cmake --build $(SAN_BUILD) -j2
	cd $(SAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure

verify: setup ## run the proofs and print the proof report
	@$(call run_pytest,verify -q)

# pytest exits 5 when it collected nothing: here that means a broken suite, so fail loudly.
PYTEST = $(PY) -m pytest
define run_pytest
	$(PYTEST) $(1); status=$$?; \
	if [ $$status -eq 5 ]; then echo "pytest collected no tests: failing on purpose" >&2; exit 1; fi; \
	exit $$status
endef

test: build sanitize ## every test (C tests, plain and sanitized; Python proofs and tests)
	cd $(RUNTIME_BUILD) && ctest --output-on-failure
	@$(call run_pytest,-q)

bench: setup ## performance figures (ratios against baselines measured in the same run)
	$(PY) -m bench

lint: setup ## ruff, cppcheck + MISRA, clang-tidy (cert, bugprone), gcc -fanalyzer, Frama-C Eva
	$(PY) analysis/lint.py --install

FUZZ_SECONDS ?= 60
FUZZ_FLAGS ?=
fuzz: setup ## fuzz each target (libFuzzer + ASan/UBSan, atheris) for FUZZ_SECONDS s each
	$(PY) fuzz/run.py --install --seconds $(FUZZ_SECONDS) $(FUZZ_FLAGS)

sim: build ## the paper's Conditions 1-3 + the pHRI task in closed loop -> out/sim/ (figures, claims)
	$(PY) -m sim run --no-csv

sim-quick: build ## smoke run: every scenario for 0.5 s -> out/sim-quick/
	$(PY) -m sim run --quick --no-csv --out out/sim-quick

firmware: build ## Cortex-M4F/M7 builds, QEMU replay, then size/stack budgets (fails when exceeded)
	$(MAKE) -C firmware qemu-test all VENV_PY=$(abspath $(PY))

PREFIX ?= /usr/local
install: ## install the C runtime (headers, libs, CMake + pkg-config packages) into PREFIX
	cmake -S runtime -B $(RUNTIME_BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null
	cmake --build $(RUNTIME_BUILD) -j2
	cmake --install $(RUNTIME_BUILD) --prefix $(PREFIX)

package-test: setup ## install into a temp prefix, build consumers (CMake, pkg-config), build the wheel
	@$(call run_pytest,packaging/tests -q)

adapters: ## build the OpenHaptics (fake HD API) and Simulink adapters and run their ctest
	cmake -S adapters -B $(BUILD)/adapters -DCMAKE_BUILD_TYPE=Release >/dev/null
	cmake --build $(BUILD)/adapters -j2
	cd $(BUILD)/adapters && ctest --output-on-failure

SOAK_STEPS ?= 1e7
soak: build ## closed-loop soak with fault injection (SOAK_STEPS=1e5 for the CI size) -> build/soak/
	$(PY) soak/run_soak.py --steps $(SOAK_STEPS) --seed 1 --rate 1e-3 --sanitize 1e6 \
	  --param-writer 50 --tsan 1e6

coverage: setup ## line/branch coverage of runtime/src -> build/coverage/; fails on an untaken fault branch
	$(PY) coverage/run_coverage.py

clean: ## remove build output (keeps .venv and generated/)
	rm -rf build out .pytest_cache .ruff_cache .hypothesis
	find . -name __pycache__ -type d -not -path './.venv/*' -prune -exec rm -rf {} +
