# One command each for a fresh machine (Python 3.11, pip, make, git):
#   make run    set up, build the FMUs and run the paper's scenarios through them
#   make test   set up and run the whole test suite
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp

.PHONY: setup test test-fast fmus run bench mutation clean

setup: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e ".[test]"
	$(PY) scripts/warm_cache.py
	touch $(STAMP)

# the suite on every core (pytest-xdist; TEST_WORKERS=0 runs it in this one process);
# tests/conftest.py keeps what a module's tests share on one worker
TEST_WORKERS ?= auto
test: $(STAMP)
	$(PY) -m pytest -q -ra --durations=15 -n $(TEST_WORKERS) --dist loadgroup

test-fast: $(STAMP)
	$(PY) -m pytest -q -m "not slow and not integration"

fmus: $(STAMP)
	$(PY) -m uvmms build-fmus systems/paper_uvmms.yaml build/fmus

run: $(STAMP)
	$(PY) -m uvmms run-paper --out results

bench: $(STAMP)
	$(PY) bench/bench_dynamics.py
	$(PY) bench/bench_cosim.py
	$(PY) bench/bench_engines.py
	$(PY) bench/bench_speed.py --seconds 4
	$(PY) bench/bench_approaches.py
	$(PY) bench/bench_study.py --runs 8 --stop 1.0 --rounds 2

# Mutation testing (not part of `make test`; about three hours on 2 cores): mutmut over the
# core Python modules, then the hand-made kernel mutations; docs/testing.md gets the
# surviving mutants with their verdicts (tests/mutation_verdicts.yaml).
mutation: $(STAMP)
	$(PY) -m pip install -q "mutmut==3.8.1"
	$(VENV)/bin/mutmut run; status=$$?; [ $$status -le 1 ] || exit $$status
	$(PY) scripts/mutation_report.py
	$(PY) scripts/kernel_mutations.py

clean:
	rm -rf build results .pytest_cache mutants
