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
PY_DEPS := scikit-build-core pybind11 usd-core numpy pytest hypothesis jinja2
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

$(VENV)/.deps-stamp: pyproject.toml | sysdeps
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PIP) install --upgrade pip
	$(PIP) install $(PY_DEPS)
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
