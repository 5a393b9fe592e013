# furrow: two commands on a fresh Debian 12 machine, run as root from the repo root:
#   make render   install what is missing, render stages/default.usda to out/
#   make test     install what is missing, run the whole test suite
# Both are idempotent: stamps in .venv/ skip what is installed and up to date.

SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
PIP := $(PY) -m pip --disable-pip-version-check -q
APT_PACKAGES := libembree-dev libopenimageio-dev libopenexr-dev libtbb-dev cmake g++ python3-dev python3-venv
PY_DEPS := scikit-build-core pybind11 usd-core numpy matplotlib pytest hypothesis jinja2 dask distributed
SOURCES := $(shell find cpp pysrc plugin -type f -not -name '*.pyc' -not -path '*/__pycache__/*' 2>/dev/null) pyproject.toml

.PHONY: render test sysdeps install schema stages test-asan clean
.DEFAULT_GOAL := render

render: install
	mkdir -p out
	$(VENV)/bin/furrow render stages/default.usda -o out/default.exr -o out/default.png --stats out/default-stats.json

test: install
	$(PY) -m pytest -q

# Debian packages: installed only when dpkg does not already have them.
sysdeps:
	@missing=""; for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	fi

# A virtual environment with furrow's Python dependencies (.venv/, .venv-asan/).
.PRECIOUS: %/.deps-stamp
%/.deps-stamp: pyproject.toml | sysdeps
	test -x $*/bin/python || $(PYTHON) -m venv $*
	$*/bin/python -m pip --disable-pip-version-check -q install --upgrade pip
	$*/bin/python -m pip --disable-pip-version-check -q install $(PY_DEPS)
	touch $@

# The package itself, built by scikit-build-core (build/ keeps CMake's cache,
# so a rebuild only compiles what changed).
$(VENV)/.install-stamp: $(VENV)/.deps-stamp $(SOURCES)
	$(PIP) install --no-build-isolation --no-deps .
	touch $@

install: sysdeps $(VENV)/.install-stamp

# Regenerate plugin/ from schemas/schema.usda (commit both).
schema: $(VENV)/.deps-stamp
	PYTHONPATH=pysrc $(PY) -m furrow.schemagen schemas/schema.usda plugin

clean:
	rm -rf build out $(VENV)

# Regenerate the example stages in stages/ from furrow.examples.stages.
stages: install
	$(PY) -m furrow.examples.stages stages

# --- Issue 5: sanitizers and fuzzing (docs/numerics.md) ----------------------
# make test-asan: the core built with AddressSanitizer + UndefinedBehaviorSanitizer
# (CMake option FURROW_SANITIZE) into its own venv .venv-asan/ (CMake tree
# build/asan/, stamps as for .venv/), then the kernel, groove, render and
# stability tests against it. Python itself is not instrumented: libasan is
# preloaded (with libstdc++, else ASan's __cxa_throw interceptor finds no real
# __cxa_throw and the first C++ exception in usd-core aborts), and leak
# detection is off (the interpreter leaks by ASan's standards). So is the
# new-delete-type-mismatch check: OpenImageIO 2.4's TextureSystem::destroy,
# inside the uninstrumented libOpenImageIO, deletes its TextureSystemImpl with
# the base class's size (ASan's report names only OIIO's frame; glibc's free
# ignores the size), and textured grooved surfaces (tests/grooves) create
# one. Any other report aborts the run (UBSan does not recover).
ASAN_VENV := .venv-asan
ASAN_PY := $(ASAN_VENV)/bin/python
ASAN_PIP := $(ASAN_PY) -m pip --disable-pip-version-check -q
ASAN_TESTS ?= tests/kernel tests/grooves tests/render tests/stability
ASAN_ENV = LD_PRELOAD="$$(gcc -print-file-name=libasan.so) $$(gcc -print-file-name=libstdc++.so)" \
  ASAN_OPTIONS=detect_leaks=0:new_delete_type_mismatch=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

$(ASAN_VENV)/.install-stamp: $(ASAN_VENV)/.deps-stamp $(SOURCES)
	$(ASAN_PIP) install --no-build-isolation --no-deps -C cmake.define.FURROW_SANITIZE=ON \
	  -C build-dir=build/asan .
	touch $@

test-asan: sysdeps $(ASAN_VENV)/.install-stamp
	$(ASAN_ENV) $(ASAN_PY) -m pytest -q -p no:cacheprovider $(ASAN_TESTS)

# make fuzz: libFuzzer on the per-footprint kernel (cpp/fuzz/fuzz_footprint.cpp),
# with ASan + UBSan, compiled with clang from cpp/src/grooves/*.cpp directly (no
# Python, no pybind11). FUZZ_RUNS executions (default 10^6, ~4-5 minutes)
# from the corpus build/fuzz/corpus/ (grown by each run) and the committed
# regression inputs cpp/fuzz/corpus/ (every past failure); a failing input is
# written to build/fuzz/crash-* (replay: build/fuzz/fuzz_footprint FILE, with
# FUZZ_DUMP=1 to print the decoded case).
CLANGXX ?= clang++-14
FUZZ_RUNS ?= 1000000
FUZZ_SEED ?= 1
FUZZ_BIN := build/fuzz/fuzz_footprint
FUZZ_SOURCES := cpp/fuzz/fuzz_footprint.cpp $(wildcard cpp/src/grooves/*.cpp cpp/src/core/*.cpp)
FUZZ_HEADERS := $(wildcard cpp/src/grooves/*.h cpp/src/core/*.h)

.PHONY: fuzz fuzz-deps
fuzz-deps:
	@dpkg -s clang-14 libclang-rt-14-dev >/dev/null 2>&1 || { \
	  echo "installing Debian packages: clang-14 libclang-rt-14-dev"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq clang-14 libclang-rt-14-dev; }

$(FUZZ_BIN): $(FUZZ_SOURCES) $(FUZZ_HEADERS) | fuzz-deps
	mkdir -p $(@D)
	$(CLANGXX) -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
	  -Icpp/src $(FUZZ_SOURCES) -o $@

fuzz: $(FUZZ_BIN)
	mkdir -p build/fuzz/corpus
	cd build/fuzz && ./fuzz_footprint -runs=$(FUZZ_RUNS) -seed=$(FUZZ_SEED) -max_len=512 \
	  -print_final_stats=1 corpus ../../cpp/fuzz/corpus
