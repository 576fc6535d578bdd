# teachbot: `make demo` runs the main job, `make test` runs lint and tests.
# Both create and reuse .venv in the project and install what they need.
SHELL := /bin/bash
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
DEB_PACKAGES := libosmesa6 libgl1 libegl1 espeak-ng libportaudio2 chromium postgresql
export MUJOCO_GL ?= osmesa
export PYOPENGL_PLATFORM ?= osmesa

MBROLA_PACKAGES := mbrola mbrola-ar1 mbrola-ar2 mbrola-us1
APT_SOURCE := /etc/apt/sources.list.d/teachbot-contrib.sources

.PHONY: demo test bench lint typecheck system voices venv clean speech-data

system: .stamp-system
.stamp-system:
	@missing=""; for p in $(DEB_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = "0" ]; then echo "Installing Debian packages:$$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	  else echo "Missing Debian packages:$$missing (run as root or install them: apt-get install$$missing)"; fi; \
	else echo "Debian packages present: $(DEB_PACKAGES)"; fi
	@touch $@

# MBROLA voices (seed 000 speaks Arabic with MBROLA) live in Debian's contrib and
# non-free components: a sources file of our own enables them; the system's own
# sources are never edited.
voices: .stamp-voices
.stamp-voices:
	@missing=""; for p in $(MBROLA_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -z "$$missing" ]; then echo "MBROLA voices present: $(MBROLA_PACKAGES)"; \
	elif [ "$$(id -u)" != "0" ]; then echo "Missing MBROLA voices:$$missing (run 'make voices' as root)"; \
	elif ! command -v apt-get >/dev/null; then echo "No apt-get here: install$$missing by hand for the MBROLA voices"; \
	else codename=$$(. /etc/os-release && echo $$VERSION_CODENAME); \
	  echo "Enabling contrib/non-free in $(APT_SOURCE) ($$codename) and installing:$$missing"; \
	  sed "s/@CODENAME@/$$codename/" packaging/debian/teachbot-contrib.sources.in > $(APT_SOURCE); \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null \
	    || echo "Could not install$$missing: the robot speaks with espeak-ng's own voices"; fi
	@touch $@

# Recordings of people for `teachbot evaluate speech --set human`: the test audio
# of pocketsphinx's source distribution (CMU, BSD licence), fetched from the
# package registry at install time and never at run time; only the audio,
# transcripts and licence are kept.
SPEECH_DATA := var/speech/pocketsphinx-test
speech-data: $(SPEECH_DATA)/.stamp
$(SPEECH_DATA)/.stamp: | $(BIN)/python
	@version=$$($(BIN)/python -c "import importlib.metadata as m; print(m.version('pocketsphinx'))") \
	  && mkdir -p var/cache/pocketsphinx-sdist $(SPEECH_DATA) \
	  && $(BIN)/pip download -q --no-deps --no-binary pocketsphinx "pocketsphinx==$$version" \
	       -d var/cache/pocketsphinx-sdist \
	  && tar xzf var/cache/pocketsphinx-sdist/pocketsphinx-$$version.tar.gz -C $(SPEECH_DATA) \
	       --strip-components=1 pocketsphinx-$$version/LICENSE \
	       pocketsphinx-$$version/test/data/goforward.raw pocketsphinx-$$version/test/data/cards \
	       pocketsphinx-$$version/test/data/librivox \
	  && echo "pocketsphinx $$version test recordings in $(SPEECH_DATA)" && touch $@ \
	  || echo "Could not fetch pocketsphinx's test recordings: evaluate speech --set human says so"

$(BIN)/python:
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip

venv: $(VENV)/.stamp-dev
$(VENV)/.stamp-dev: pyproject.toml | $(BIN)/python
	@echo "Installing teachbot and its dependencies into $(VENV) ..."
	$(BIN)/pip install -q -e '.[dev]'
	@touch $@

demo: system voices venv
	$(BIN)/teachbot demo --out out/demo

lint: venv
	$(BIN)/ruff check src tests benchmarks
	$(MAKE) --no-print-directory typecheck

# The strict set of mypy (pyproject.toml [tool.mypy]): the pure layers learning, control
# and the typed vision modules.
TYPED_STRICT := -p teachbot.learning -p teachbot.control \
	-m teachbot.vision.depth -m teachbot.vision.kind -m teachbot.vision.rgbd \
	-m teachbot.vision.geometry -m teachbot.vision.metrics -m teachbot.vision.image
typecheck: venv
	$(BIN)/mypy $(TYPED_STRICT)

test: system voices venv lint
	$(BIN)/pytest -q --durations=15

bench: system venv speech-data
	@for f in benchmarks/bench_*.py; do echo "== $$f"; $(BIN)/python $$f || exit 1; done

clean:
	rm -rf $(VENV) .stamp-system .stamp-voices out build *.egg-info
