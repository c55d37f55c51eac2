# Every set-up step lives here: `make test` and `make demo` work on a fresh machine.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: test demo lint bench clean win64-toolchain

# the C kernel is compiled by the package's build (setup.py): a changed source rebuilds it
KERNEL_SOURCES := $(wildcard rotor_fmu/kernel/*.c rotor_fmu/kernel/*.h)

$(STAMP): pyproject.toml setup.py $(KERNEL_SOURCES)
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

lint: $(STAMP)
	$(PY) -m ruff check rotor_fmu tests benchmarks integration tables tools examples
	$(PY) -m ruff format --check rotor_fmu tests benchmarks integration tables tools examples

test: $(STAMP) lint
	$(PY) -m pytest -q

demo: $(STAMP)
	mkdir -p out
	$(VENV)/bin/rotor-fmu build-fmu --out fmus
	$(VENV)/bin/fmpy validate fmus/AutorotatingRotor.fmu
	$(VENV)/bin/fmpy validate fmus/AutorotatingRotorNative.fmu
	$(VENV)/bin/rotor-fmu case --alpha-s 10 --theta0 2 --b1 0 --v 200 | tee out/seed_case.txt
	$(VENV)/bin/rotor-fmu case --alpha-s 2 --theta0 -13.25 --b1 -15 --v 700 | tee out/headline_case.txt
	$(VENV)/bin/rotor-fmu case --alpha-s 2 --theta0 -13.25 --b1 -15 --v 700 --json > out/headline_case.json
	# the headline line's periodic solutions through its steady window and folds (docs/periodic.md)
	$(VENV)/bin/rotor-fmu continue --along theta0 --from -12.9 --to -16 --alpha-s 2 --b1 -15 --v 700 --out out/headline_branch.csv --no-progress
	$(VENV)/bin/rotor-fmu plot out/headline_branch.csv --out out
	# every steady window of the headline line, edges to 0.02 deg (docs/periodic.md)
	$(VENV)/bin/rotor-fmu envelope --alpha-s 2 --b1 -15 --v 700 --theta0=-11,-16 --seed-inertia-factor 0.1 --out out/headline_envelope --no-progress
	# the adverse schedule at the measured airspeed, then as the shipped JSBSim script (its settings are
	# JSBSim tables of the airspeed): both meet the goal (docs/flight.md)
	$(VENV)/bin/rotor-fmu fly --schedule integration/data/schedule_adverse.csv --fmu fmus/AutorotatingRotor.fmu --out out/flight_adverse --no-progress
	$(VENV)/bin/rotor-fmu fly --schedule adverse --fmu fmus/AutorotatingRotor.fmu --out out/flight_adverse_script --no-progress
	# the fixed (B1 = 0) schedule is expected to miss its goal (exit status 1): see docs/flight.md
	-$(VENV)/bin/rotor-fmu fly --schedule fixed --fmu fmus/AutorotatingRotor.fmu --out out/flight_fixed --no-progress

bench: $(STAMP)
	$(PY) benchmarks/bench_engine.py
	$(PY) benchmarks/bench_fmu.py
	$(PY) benchmarks/bench_sweep.py
	$(PY) benchmarks/bench_flight.py

# optional: Debian's mingw-w64 cross-compiler (~100 MB); with it `rotor-fmu build-fmu` adds a win64
# binary to the native FMU (not run on Windows here)
win64-toolchain:
	apt-get update && apt-get install -y gcc-mingw-w64-x86-64

clean:
	rm -rf $(VENV) out .pytest_cache build rotor_fmu/kernel/_tsm_kernel*.so
