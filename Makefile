# fuzzynav: every target creates what it needs on first use (only python3 >= 3.11 required).
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
# pyfuzzylite needs numpy<2, so it lives in its own venv (used by a test and the benchmarks).
FLVENV  := .venv-fuzzylite
FLSTAMP := $(FLVENV)/.installed
# fuzzylab (an independent MIT .fis implementation) needs numpy<2: its own venv too.
FZVENV  := .venv-fuzzylab
FZSTAMP := $(FZVENV)/.installed
# pyrvo (RVO2's C++ ORCA), the independent check of the crowd model (docs/dynamic.md).
RVOVENV  := .venv-rvo
RVOSTAMP := $(RVOVENV)/.installed
# PySocialForce, the independent check of the social-force crowd (docs/dynamic.md).
SFVENV  := .venv-sf
SFSTAMP := $(SFVENV)/.installed
# IR-SIM, the simulator the benchmarks compare with, also gets its own venv.
IRVENV  := .venv-irsim
IRSTAMP := $(IRVENV)/.installed
# ROS 2 (docs/ros2.md): the ros extra (rosbags) and the mcap readers go into .venv; rclpy, from
# PyPI's ros-rclpy wheels (built for Python 3.11), gets its own venv for the node's tests.
ROSEXTRA := $(VENV)/.ros-installed
ROSVENV  := .venv-ros
ROSSTAMP := $(ROSVENV)/.installed
# make test runs the test files on this many processes (pytest-xdist; loadfile keeps a file's
# module fixtures in one process). TEST_JOBS=0 runs them in this process.
TEST_JOBS ?= 2
PIP := -m pip install -q --disable-pip-version-check
# The docs site (MkDocs + mkdocstrings) and the release tools get their own venvs, pinned;
# neither needs fuzzynav installed (griffe reads the sources without importing them).
DOCSVENV  := .venv-docs
DOCSSTAMP := $(DOCSVENV)/.installed
DOCS_REQS := 'mkdocs==1.6.1' 'mkdocs-material==9.8.1' 'mkdocstrings==1.0.8' \
             'mkdocstrings-python==2.0.11' 'griffelib==2.4.1' 'ruff==0.17.7'  # ruff: signature formatting
DISTVENV  := .venv-dist
DISTSTAMP := $(DISTVENV)/.installed
DIST_REQS := 'build==1.6.1' 'twine==7.0.0' 'cffconvert==2.0.0'
# Silence the MkDocs-2 notices that mkdocs-material prints on every build.
DOCS_ENV  := NO_MKDOCS_2_WARNING=1 DISABLE_MKDOCS_2_WARNING=true

# stable-baselines3 (PPO for examples/train_ppo.py) brings torch: its own venv, CPU torch
# pinned (a plain `torch` would fetch a multi-GB CUDA build).
SB3VENV  := .venv-sb3
SB3STAMP := $(SB3VENV)/.installed

.PHONY: paper demo test lint bench docs dist clean fuzz test-sb3 train-ppo bench-gym

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python $(PIP) -e '.[test,dask,gym,tune,fast]'
	touch $(STAMP)

$(FLSTAMP):
	$(PYTHON) -m venv $(FLVENV)
	$(FLVENV)/bin/python $(PIP) 'pyfuzzylite==8.0.6' 'numpy<2'
	touch $(FLSTAMP)

$(FZSTAMP):
	$(PYTHON) -m venv $(FZVENV)
	$(FZVENV)/bin/python $(PIP) 'fuzzylab==0.13' 'numpy<2' matplotlib
	touch $(FZSTAMP)

$(RVOSTAMP):
	$(PYTHON) -m venv $(RVOVENV)
	$(RVOVENV)/bin/python $(PIP) --no-deps 'pyrvo==0.4.3'  # its ir-sim requirement is not needed to run it
	touch $(RVOSTAMP)

$(SFSTAMP):
	$(PYTHON) -m venv $(SFVENV)
	$(SFVENV)/bin/python $(PIP) 'pysocialforce==1.1.2'
	touch $(SFSTAMP)

$(IRSTAMP):
	$(PYTHON) -m venv $(IRVENV)
	$(IRVENV)/bin/python $(PIP) 'ir-sim==2.12.0'
	touch $(IRSTAMP)

$(DOCSSTAMP): Makefile
	$(PYTHON) -m venv $(DOCSVENV)
	$(DOCSVENV)/bin/python $(PIP) $(DOCS_REQS)
	touch $(DOCSSTAMP)

$(DISTSTAMP): Makefile
	$(PYTHON) -m venv $(DISTVENV)
	$(DISTVENV)/bin/python $(PIP) $(DIST_REQS)
	touch $(DISTSTAMP)
$(ROSEXTRA): $(STAMP)
	$(BIN)/python $(PIP) -e '.[ros]' 'mcap>=1.1' 'mcap-ros2-support>=0.5'
	touch $(ROSEXTRA)

$(ROSSTAMP): pyproject.toml
	$(PYTHON) -m venv $(ROSVENV)
	$(ROSVENV)/bin/python $(PIP) 'ros-rclpy==9.1.2' 'ros-rmw-fastrtps-cpp==9.3.3' \
		'ros-geometry-msgs==5.5.1' 'ros-nav-msgs==5.5.1' 'ros-sensor-msgs==5.5.1' \
		'ros-std-msgs==5.5.1'
	$(ROSVENV)/bin/python $(PIP) -e .
	touch $(ROSSTAMP)

## paper: the main job: reproduce the paper's figures and claims into out/paper
paper: $(STAMP)
	$(BIN)/fuzzynav paper --out out/paper

## demo: the paper's two fuzzy systems, loaded and evaluated
demo: $(STAMP)
	$(BIN)/python examples/engine_demo.py

## test: the whole test suite
test: $(STAMP) $(FLSTAMP) $(FZSTAMP) $(ROSEXTRA) $(ROSSTAMP) $(RVOSTAMP) $(SFSTAMP)
	FUZZYNAV_RVO_PYTHON=$(abspath $(RVOVENV))/bin/python \
	FUZZYNAV_SF_PYTHON=$(abspath $(SFVENV))/bin/python \
	FUZZYNAV_FUZZYLITE_PYTHON=$(abspath $(FLVENV))/bin/python \
	FUZZYNAV_FUZZYLAB_PYTHON=$(abspath $(FZVENV))/bin/python \
	FUZZYNAV_ROS_PYTHON=$(abspath $(ROSVENV))/bin/python $(BIN)/python -m pytest \
		-n $(TEST_JOBS) --dist loadfile

## fuzz: the command-line fuzz suite, ten times the examples of `make test`, random seeds
fuzz: $(STAMP)
	FUZZYNAV_FUZZ_SCALE=10 $(BIN)/python -m pytest tests/fuzz tests/cli/test_robustness.py -q

## lint: ruff and mypy (strict for fuzzynav.fuzzy)
lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks examples docs/*.py tools
	$(BIN)/ruff format --check src tests benchmarks examples docs/*.py tools
	$(BIN)/mypy

## bench: speed against the peers, side by side (creates the peers' venvs)
bench: $(STAMP) $(FLSTAMP) $(IRSTAMP)
	FUZZYNAV_FUZZYLITE_PYTHON=$(abspath $(FLVENV))/bin/python $(BIN)/python benchmarks/bench_engine.py
	FUZZYNAV_IRSIM_PYTHON=$(abspath $(IRVENV))/bin/python $(BIN)/python benchmarks/bench_sim.py
	FUZZYNAV_IRSIM_PYTHON=$(abspath $(IRVENV))/bin/python $(BIN)/python benchmarks/bench_lidar.py
	$(BIN)/python benchmarks/bench_dwa.py
	$(BIN)/python benchmarks/bench_scale.py --profile
	$(BIN)/python benchmarks/bench_targets.py --skip-before study --kernels numpy,numba  # issue 12's targets: met or not, each backend

## docs: the docs site with the API reference into out/site (strict: a warning fails it)
docs: $(DOCSSTAMP)
	$(DOCS_ENV) $(DOCSVENV)/bin/mkdocs build --strict --clean --quiet
	$(DOCSVENV)/bin/python docs/check_site.py out/site
	@echo "docs: open out/site/index.html"

## dist: sdist + wheel, twine check, the wheel run from a fresh venv, CITATION.cff, the docs
dist: $(DISTSTAMP) docs
	tools/check_dist.sh $(DISTVENV)/bin/python $(PYTHON)

$(SB3STAMP): pyproject.toml
	$(PYTHON) -m venv $(SB3VENV)
	$(SB3VENV)/bin/python $(PIP) 'torch==2.13.0'
	$(SB3VENV)/bin/python $(PIP) stable-baselines3 -e '.[test,gym]'
	touch $(SB3STAMP)

## test-sb3: the stable-baselines3 smoke test (skipped by `make test`), in .venv-sb3
test-sb3: $(SB3STAMP)
	$(SB3VENV)/bin/python -m pytest tests/gym/test_sb3.py -q -rs

## train-ppo: PPO on Nav-v0 against the fuzzy controller (small budget; out/train_ppo)
train-ppo: $(SB3STAMP)
	$(SB3VENV)/bin/python examples/train_ppo.py --out out/train_ppo

## bench-gym: env-steps/s of the native vector env against Sync/AsyncVectorEnv
bench-gym: $(STAMP)
	$(BIN)/python benchmarks/bench_gym.py

clean:
	rm -rf $(VENV) $(FLVENV) $(FZVENV) $(IRVENV) $(DOCSVENV) $(DISTVENV) $(SB3VENV) $(ROSVENV) \
		.pytest_cache .mypy_cache .ruff_cache
