# Two commands do everything on a fresh machine:
#   make run   — create .venv, install, show the package working on the default robot
#   make test  — create .venv, install, run every test
# Every ROS process started from here stays on this host (SHM transport,
# localhost discovery) on its own ROS domain.

PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

export FASTDDS_BUILTIN_TRANSPORTS := SHM
export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST
# make run/test pick a domain of their own unless one is given (0-101)
ROS_DOMAIN_ID ?= $(shell $(PYTHON) -c 'import random; print(random.randint(1, 101))')
export ROS_DOMAIN_ID

BENCH_VENV ?= .venv-bench
BENCH_PY := $(BENCH_VENV)/bin/python
BENCH_PEERS := eaik ik-geo ikpy roboticstoolbox-python pybullet

.PHONY: run test install clean bench bench-cold warmup

install: $(STAMP)

$(STAMP): setup.py setup.cfg package.xml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -e '.[ros,plot,maps,test]'
	touch $(STAMP)

# the kernels' compile cache (python -m ik_core warmup): filled once per source state, loaded after
# that; every family also compiles on its first use
warmup: $(STAMP)
	$(PY) -m ik_core warmup

# the demo's robot is the 3R lecture's: its family (pieper_3r) and what paths share
run: $(STAMP)
	$(PY) -m ik_core warmup --family pieper_3r --family shared
	@echo "== ik_node on the default robot (urdf/custom_3R_new.urdf): the seed target, every branch, a solver switch, pictures in out/"
	$(PY) -m ik_node.demo

# the static checks (linters, doc links) need no kernels: they run while the warmup compiles on one
# core; then two workers, the ROS tests in order on one, the core tests shared out (test/conftest.py)
STATIC_TESTS := test/test_flake8.py test/test_pep257.py test/test_lint.py test/test_docs_links.py
test: $(STAMP)
	$(PY) -m ik_core warmup & warm=$$!; \
	  $(PY) -m pytest -q $(STATIC_TESTS); static=$$?; \
	  wait $$warm && test $$static -eq 0
	$(PY) -m pytest -q -n 2 --dist loadgroup test $(addprefix --ignore=,$(STATIC_TESTS))

# Benchmarks in a venv of their own (the peers are large and never needed by the package)
$(BENCH_VENV)/.installed: setup.py setup.cfg
	test -x $(BENCH_PY) || $(PYTHON) -m venv $(BENCH_VENV)
	$(BENCH_PY) -m pip install --quiet --disable-pip-version-check -e '.[maps]' $(BENCH_PEERS)
	touch $@

bench: $(BENCH_VENV)/.installed warmup
	$(BENCH_PY) bench/compare.py
	$(BENCH_PY) bench/bench_pieper.py
	$(BENCH_PY) bench/dq_vs_poe.py
	$(PY) bench/target_types.py
	$(PY) bench/node_latency.py --seconds 30
	$(PY) bench/path_and_points.py
	$(BENCH_PY) bench/reach_map.py
	$(PY) bench/robustness.py  # ROS: in .venv; its section of bench/RESULTS.md survives compare.py

# first use on empty kernel caches: the first solves, the warmup, a cold node, make run on a clone
bench-cold: $(STAMP)
	$(PY) bench/cold_start.py --fresh-clone

clean:
	rm -rf $(VENV) $(BENCH_VENV) build *.egg-info .pytest_cache .hypothesis
