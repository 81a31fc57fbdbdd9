# rotclone_sim: every target creates the virtual environment first if it is missing.
VENV ?= .venv
PY := $(VENV)/bin/python
ROTCLONE := $(VENV)/bin/rotclone
STAMP := $(VENV)/.installed

UR5_MESHES := assets/ur5_meshes/meshes.json

.PHONY: meshes ur5-meshes-or-shells demo test test-all test-ci check assets scenes record-demos plan sweep-quick fig3 fig4 arms video regress \
	robustness strategies predictions place-accuracy plate planners planners-quick stills strip bench sysdeps report examples clean

$(STAMP): pyproject.toml
	python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

# Mesa EGL and OSMesa (offscreen rendering without a GPU or display) and chromium (checks the
# report pages); installed when missing, as root.
sysdeps:
	@bash scripts/install_sysdeps.sh

# The real UR5 look: the rtb-data sdist (ROS-Industrial ur_description, BSD-3) is fetched as
# a file from pip's index (PIP_INDEX_URL honoured; pinned sha256, no build code run) into
# ~/.cache/rotclone_sim and its UR5 visual meshes converted into the git-ignored
# assets/ur5_meshes/ (an installed wheel: ~/.cache/rotclone_sim/ur5_meshes/). Nothing
# downloads at run time; without it the UR5 wears its procedural shells.
meshes: $(STAMP)
	$(ROTCLONE) meshes

$(UR5_MESHES):
	$(MAKE) meshes

# The real meshes when they can be had; else the reason in one line, and the demo goes on.
ur5-meshes-or-shells: $(STAMP)
	@test -f $(UR5_MESHES) || $(ROTCLONE) meshes || echo "make demo: no real UR5 meshes \
	(the line above says why); the UR5 wears its procedural shells"

demo: $(STAMP) sysdeps ur5-meshes-or-shells
	$(ROTCLONE) demo --out results/demo

# The fast tier (pyproject.toml's addopts: no physics, render, wheel, study or slow test),
# failing under 70 % of rotclone_sim's lines run; then every other tier, so each test runs
# once (README, "Tests").
CI_TIERS := physics or render or wheel or study
TIERS := $(CI_TIERS) or slow
# The marked tiers run their test files on every core (pytest-xdist), a file's tests on one
# worker so that its module fixtures are built once.
PARALLEL := -n auto --dist loadfile

test: $(STAMP) sysdeps
	MUJOCO_GL=egl $(PY) -m pytest -q --cov=rotclone_sim --cov-report= --cov-fail-under=70

test-all: test
	MUJOCO_GL=egl $(PY) -m pytest -q $(PARALLEL) -m "$(TIERS)"

# Every tier but the slow cross-checks (about 40 min less than `make test-all`, which is
# what CI runs: .ci/run).
test-ci: test
	MUJOCO_GL=egl $(PY) -m pytest -q $(PARALLEL) -m "($(CI_TIERS)) and not slow"

check: $(STAMP)
	$(PY) -m ruff check rotclone_sim tests benchmarks examples
	$(PY) -m ruff format --check rotclone_sim tests benchmarks examples
	$(PY) -m mypy rotclone_sim

assets: $(STAMP)
	$(ROTCLONE) assets

scenes: $(STAMP)
	$(ROTCLONE) scenes

record-demos: $(STAMP)
	$(ROTCLONE) record-demos

plan: $(STAMP)
	$(ROTCLONE) plan --x 0.45 --y 0.10 --out results/plan/plan.json --plot results/plan/plan.png

sweep-quick: $(STAMP)
	$(ROTCLONE) sweep --step 0.1 --rotations 1 --out results/sweep-quick/unrotated
	$(ROTCLONE) sweep --step 0.1 --rotations 16 --out results/sweep-quick/rotated \
		--baseline results/sweep-quick/unrotated --symmetry

fig3: $(STAMP)
	$(ROTCLONE) sweep --rotations 1 --out results/fig3

fig4: fig3
	$(ROTCLONE) sweep --rotations 16 --out results/fig4 --baseline results/fig3 --symmetry

# Figure 3 and 4 of every target arm (5 cm closed-form arms, 10 cm the others) and one table,
# results/arms/arms.md; resumable. The UR arms take minutes; the Niryo One and the Panda hours.
arms: $(STAMP)
	$(ROTCLONE) arms --out results/arms

video: $(STAMP) sysdeps
	$(ROTCLONE) pickup --x 0.45 --y 0.10 --tomato ripe --video results/video/pickup.mp4 \
		--out results/video/result.json

regress: $(STAMP) sysdeps
	$(ROTCLONE) regress --out results/regress

# Success rate against one factor at a time (docs/physics.md); about 30 min on 2 cores.
robustness: $(STAMP) sysdeps
	$(ROTCLONE) robustness --out results/robustness

# The static model's thresholds (d_tilt, d_vert, m*) against the fork rig, with other
# constants and the convergence check (docs/physics.md, "Predictions"); resumable.
predictions: $(STAMP) sysdeps
	$(ROTCLONE) predictions --out results/predictions

# Pick and place (docs/physics.md, "Pick and place"): the placement error over 30 seeded
# runs per preset (resumable), and three slices in a row on a platter with a video.
place-accuracy: $(STAMP) sysdeps
	$(ROTCLONE) place-accuracy --out results/place-accuracy

plate: $(STAMP) sysdeps
	$(ROTCLONE) plate --out results/plate

strategies: $(STAMP) sysdeps
	$(ROTCLONE) strategies --out results/strategies --workers 2

# Every planner on the same cells (maps at 10 cm, the 40-cell eps series, each planner's plan
# in physics at 20 locations); resumable, writes results/planners/planners.md and figures.
planners: $(STAMP) sysdeps
	$(ROTCLONE) planners --out results/planners

# The same at CI size (maps at 0.5 m, 6 series cells, 2 physics locations): about 3 min.
planners-quick: $(STAMP) sysdeps
	$(ROTCLONE) planners --quick --out results/planners-quick

stills: $(STAMP) sysdeps
	$(ROTCLONE) stills --out docs/images

# The README's frame strip: six moments of the default ripe pickup, close view above side view.
strip: $(STAMP) sysdeps
	$(ROTCLONE) strip --x 0.45 --y 0.10 --tomato ripe --out docs/images/pickup_strip.png

# One self-contained HTML page of an output folder: make report DIR=results/fig4
report: $(STAMP)
	$(ROTCLONE) report $(DIR)

examples: $(STAMP) sysdeps
	$(PY) examples/plan_one_slice.py
	$(PY) examples/pickup_video.py results/examples/pickup.mp4
	$(PY) examples/small_sweep.py

bench: $(STAMP)
	$(PY) benchmarks/bench_plan.py
	$(PY) benchmarks/bench_sweep.py
	$(PY) benchmarks/bench_physics.py
	$(PY) benchmarks/pickup_parts.py

clean:
	rm -rf results .pytest_cache .ruff_cache .mypy_cache .coverage
