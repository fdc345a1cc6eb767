# The README's two commands: `make demo` (set up, build, fly the LEO mission) and `make test`
# (set up, build, run every test through CTest). CI=true turns warnings into errors.
BUILD_DIR ?= build
SAN_DIR ?= build-sanitize
JOBS ?= $(shell nproc)
BUILD_TYPE ?= Release
WERROR := $(if $(filter true,$(CI)),ON,OFF)
LTSG := $(BUILD_DIR)/apps/ltsg/ltsg

.PHONY: all deps configure build demo models package test test-sanitize fuzz lint bench bench-budget bench-startup format format-check clean

all: build

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DLTSG_WARNINGS_AS_ERRORS=$(WERROR) \
	  -DLTSG_BUILD_TESTS=ON -DLTSG_BUILD_BENCHMARKS=ON -DLTSG_BUILD_APPS=ON

build: configure
	cmake --build $(BUILD_DIR) --parallel $(JOBS)

# The LEO mission with the L-TSG (shipped models/leo) next to the TSG from the same start, then
# the figures and report: out/demo-leo/{ltsg,tsg}/, out/demo-leo/report.md, out/demo-leo/figures/.
# Builds the ltsg program only (no tests, benchmarks or LibTorch training).
demo: configure
	cmake --build $(BUILD_DIR) --parallel $(JOBS) --target ltsg_cli
	$(LTSG) simulate scenarios/leo.toml --governor ltsg,tsg --out out/demo-leo
	$(LTSG) report out/demo-leo

# Regenerates the shipped models from scratch: 500-trajectory TSG datasets (data/, not tracked),
# then one DAgger round per orbit (scripts/dagger.py: train on the TSG dataset, fly that model
# and relabel its states with the TSG, retrain on the union) with configs/<scenario>.toml, the
# round's files in data/models/<scenario>/. The MLP ablation trains on the TSG dataset alone.
# models/leo_sso is `ltsg learn` with the sizes its 15-minute budget chose (docs/learning.md,
# "Your own model in one command"); models/leo_family and models/heo_family are `ltsg learn` on
# the family files (docs/learning.md, "One model for a family of orbits"). Resumable: rerun after an interruption. Wall time on the
# 2-core machine: about 3.1 h, the sum of the steps' measured times (docs/learning.md, "Shipped
# models"); it was never timed as one run.
models: build
	test -f data/leo-500.h5 || $(LTSG) dataset scenarios/leo.toml --trajectories 500 --seed 1 \
	  --out data/leo-500.h5 --resume
	/usr/bin/python3 scripts/dagger.py --ltsg $(LTSG) --scenario scenarios/leo.toml \
	  --config configs/leo.toml --base data/leo-500.h5 --rounds 1 --eval-runs 0 \
	  --out data/models/leo --jobs $(JOBS) --install models/leo
	test -f data/molniya-500.h5 || $(LTSG) dataset scenarios/molniya.toml --trajectories 500 \
	  --seed 1 --out data/molniya-500.h5 --resume
	/usr/bin/python3 scripts/dagger.py --ltsg $(LTSG) --scenario scenarios/molniya.toml \
	  --config configs/molniya.toml --base data/molniya-500.h5 --rounds 1 --eval-runs 0 \
	  --out data/models/molniya --jobs $(JOBS) --install models/molniya
	$(LTSG) train --data data/molniya-500.h5 --scenario scenarios/molniya.toml \
	  --config configs/molniya-mlp.toml --out models/molniya-mlp --jobs $(JOBS) --resume --force
	$(LTSG) learn scenarios/leo_sso.toml --out models/leo_sso --budget-minutes 0 --trajectories 500 \
	  --jobs $(JOBS) $$(test -f models/leo_sso.learn/plan.json && echo --resume || echo --force)
	$(LTSG) learn families/leo.toml --out models/leo_family --budget-minutes 0 --trajectories 500 \
	  --jobs $(JOBS) $$(test -f models/leo_family.learn/plan.json && echo --resume || echo --force)
	$(LTSG) learn families/heo.toml --config configs/heo_family.toml --out models/heo_family \
	  --budget-minutes 0 --trajectories 300 --jobs $(JOBS) \
	  $$(test -f models/heo_family.learn/plan.json && echo --resume || echo --force)

# A Debian package of the whole install (CPack, CMakeLists.txt): $(BUILD_DIR)/ltsg_<version>_<arch>.deb.
package: build
	cd $(BUILD_DIR) && cpack -G DEB

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure --parallel $(JOBS) --timeout 900

# Same suite under AddressSanitizer + UndefinedBehaviorSanitizer (benchmarks not built), with
# the property tests at 1/10 of their samples (LTSG_TEST_SCALE) and without the mpirun tests
# (Open MPI's own allocations trip LeakSanitizer). Tests labelled torch run with leak checks off
# (LibTorch's static allocations), set per test in cmake/LtsgHelpers.cmake. LTSG_TEST_SHARDS:
# the cases of an executable run in a few processes that share the shipped models. The Python
# scripts' tests (label python: the browser report, the DAgger loop) drive the CLI and run in
# `make test` only; the C++ they reach is tested under the sanitizers by its own tests.
# SANITIZE_SCOPE=ON adds ASan's stack-use-after-scope check, which makes the suite about 4x
# slower (README "Development"); the fuzz targets always have it.
SANITIZE_SCOPE ?= OFF
# Line tables only (-g1): reports keep function, file and line; objects are 3.5x smaller and
# compile 29 % faster than with -g (README "Development").
SAN_DEBUG_FLAGS ?= -O2 -g1 -DNDEBUG
test-sanitize: deps
	cmake -S . -B $(SAN_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLTSG_WARNINGS_AS_ERRORS=$(WERROR) \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$(SAN_DEBUG_FLAGS)" -DCMAKE_C_FLAGS_RELWITHDEBINFO="$(SAN_DEBUG_FLAGS)" \
	  -DLTSG_SANITIZE="address;undefined" -DLTSG_SANITIZE_SCOPE=$(SANITIZE_SCOPE) \
	  -DLTSG_BUILD_BENCHMARKS=OFF -DLTSG_TEST_SHARDS=ON
	cmake --build $(SAN_DIR) --parallel $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LTSG_TEST_SCALE=0.1 GTEST_FILTER='-*.Mpirun*' ctest --test-dir $(SAN_DIR) \
	  --output-on-failure --parallel $(JOBS) --timeout 1800 -LE 'install|browser|python|cross'

# libFuzzer smoke run (clang 14): each target for FUZZ_SECONDS on a copy of the seed corpus.
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 30
fuzz: deps
	CC=clang-14 CXX=clang++-14 cmake -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$(SAN_DEBUG_FLAGS)" -DCMAKE_C_FLAGS_RELWITHDEBINFO="$(SAN_DEBUG_FLAGS)" \
	  -DLTSG_FUZZ=ON -DLTSG_SANITIZE="address;undefined;fuzzer-no-link" -DLTSG_BUILD_TESTS=OFF \
	  -DLTSG_BUILD_BENCHMARKS=OFF -DLTSG_BUILD_APPS=OFF -DLTSG_WITH_TORCH=OFF
	cmake --build $(FUZZ_DIR) --parallel $(JOBS) --target scenario_fuzzer record_fuzzer model_fuzzer \
	  part_fuzzer results_fuzzer
	for t in scenario record model part results; do \
	  rm -rf $(FUZZ_DIR)/corpus-$$t && cp -r fuzz/corpus/$$t $(FUZZ_DIR)/corpus-$$t && \
	  $(FUZZ_DIR)/fuzz/$${t}_fuzzer -max_total_time=$(FUZZ_SECONDS) -max_len=8192 \
	    -artifact_prefix=$(FUZZ_DIR)/crash-$$t- $(FUZZ_DIR)/corpus-$$t || exit 1; \
	done

# Static analysis: clang-tidy (.clang-tidy, each disabled check explained there) and cppcheck.
# A file whose preprocessed source and flags passed clang-tidy before is not analysed again
# (scripts/clang-tidy-cached.sh).
# Fails on any finding. src/learn/trainer.cpp is left to cppcheck: clang 14 cannot parse
# LibTorch 1.13's headers with libstdc++ 12 in C++20 (incomplete c10::IValue in std::vector).
lint: configure
	@out=$$( (ls src/*/*.cpp apps/ltsg/*.cpp; test ! -d $(BUILD_DIR)/python || ls python/src/*.cpp) | grep -v src/learn/trainer.cpp | xargs -P $(JOBS) -n 4 bash scripts/clang-tidy-cached.sh $(BUILD_DIR); \
	  cppcheck --enable=warning,performance,portability --std=c++20 --inline-suppr --quiet \
	    --suppress=missingIncludeSystem --suppress=missingInclude -I include -I $(BUILD_DIR)/generated \
	    src apps 2>&1); \
	if echo "$$out" | grep -q "warning\|error"; then echo "$$out"; exit 1; else echo "lint: clean"; fi

bench: build
	mkdir -p bench/results
	$(BUILD_DIR)/bench/ltsg_benchmarks --benchmark_out=bench/results/$(shell hostname)-$(shell date +%Y%m%d).json \
	  --benchmark_out_format=json

# The update-budget table of docs/performance.md: 100-run campaigns per orbit, governor and
# budget (0, 1, 2, 4 horizons); about 15 min on the 2-core machine.
bench-budget: build
	mkdir -p bench/results
	$(BUILD_DIR)/bench/ltsg_update_budget --runs 100 --seed 1 --jobs $(JOBS) \
	  --out bench/results/$(shell hostname)-$(shell date +%Y%m%d)-budget.json

# Whole-command start-up (hyperfine): ltsg --version, ltsg-train --version, and one nominal LEO
# mission with the TSG (docs/performance.md, "Start-up").
STARTUP_OUT := $(CURDIR)/bench/results/$(shell hostname)-$(shell date +%Y%m%d)-startup.json
bench-startup: build
	mkdir -p bench/results
	cd $$(mktemp -d) && hyperfine -N --warmup 3 --runs 20 --export-json $(STARTUP_OUT) \
	  '$(CURDIR)/$(LTSG) --version' '$(CURDIR)/$(BUILD_DIR)/apps/ltsg/ltsg-train --version' \
	  '$(CURDIR)/$(LTSG) simulate $(CURDIR)/scenarios/leo.toml --governor tsg --quiet --out sim'

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

# CI: every C++ file as clang-format (14, .clang-format) would write it.
format-check:
	clang-format --dry-run --Werror $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD_DIR) $(SAN_DIR)
