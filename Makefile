# rotclone_sim: every target creates the virtual environment first if it is missing.
VENV ?= .venv
PY := $(VENV)/bin/python
ROTCLONE := MUJOCO_GL=$${MUJOCO_GL:-egl} $(VENV)/bin/rotclone
STAMP := $(VENV)/.installed

.PHONY: demo test test-all check assets scenes demos plan sweep-quick fig3 fig4 video regress \
	bench sysdeps clean

$(STAMP): pyproject.toml
	python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

# Mesa's EGL (offscreen rendering without a GPU or display); installed when missing, as root.
sysdeps:
	@bash scripts/install_sysdeps.sh

demo: $(STAMP) sysdeps
	$(ROTCLONE) demo --out results/demo

test: $(STAMP) sysdeps
	MUJOCO_GL=egl $(PY) -m pytest -q

test-all: $(STAMP) sysdeps
	MUJOCO_GL=egl $(PY) -m pytest -q -m ""

check: $(STAMP)
	$(PY) -m ruff check rotclone_sim tests benchmarks
	$(PY) -m ruff format --check rotclone_sim tests benchmarks
	$(PY) -m mypy rotclone_sim

assets: $(STAMP)
	$(ROTCLONE) assets

scenes: $(STAMP)
	$(ROTCLONE) scenes

demos: $(STAMP)
	$(ROTCLONE) demos

clean:
	rm -rf results .pytest_cache .ruff_cache .mypy_cache
