# teachbot: `make demo` runs the main job, `make test` runs lint and tests.
# Both create and reuse .venv in the project and install what they need.
SHELL := /bin/bash
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
DEB_PACKAGES := libosmesa6 libgl1 libegl1 espeak-ng
export MUJOCO_GL ?= osmesa
export PYOPENGL_PLATFORM ?= osmesa

.PHONY: demo test bench lint system venv clean

system: .stamp-system
.stamp-system:
	@missing=""; for p in $(DEB_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = "0" ]; then echo "Installing Debian packages:$$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	  else echo "Missing Debian packages:$$missing (run as root or install them: apt-get install$$missing)"; fi; \
	else echo "Debian packages present: $(DEB_PACKAGES)"; fi
	@touch $@

$(BIN)/python:
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip

venv: $(VENV)/.stamp-dev
$(VENV)/.stamp-dev: pyproject.toml | $(BIN)/python
	@echo "Installing teachbot and its dependencies into $(VENV) ..."
	$(BIN)/pip install -q -e '.[dev]'
	@touch $@

demo: system venv
	$(BIN)/teachbot demo --out out/demo

lint: venv
	$(BIN)/ruff check src tests benchmarks

test: system venv lint
	$(BIN)/pytest -q

bench: system venv
	@for f in benchmarks/bench_*.py; do echo "== $$f"; $(BIN)/python $$f || exit 1; done

clean:
	rm -rf $(VENV) .stamp-system out build *.egg-info
