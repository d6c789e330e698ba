# The two commands of the README: `make study` (the main job) and `make test` (every test).
# Both start with `setup`, which installs only what is missing.

PYTHON := .venv/bin/python
FMU := target/fmu/SteeringSystem.fmu
# The manoeuvre harness is used from its source tree.
HARNESS := PYTHONPATH=harness/src

.PHONY: setup fmu study sweep sweep-law test test-rust test-python test-win64 memcheck bench bench-python bench-fmpy clean

setup:
	bash scripts/setup.sh

# build.rs packages the .fmu as part of the release build.
fmu: setup
	cargo build --release

# The study's three manoeuvres at the default parameters, the steering-ratio study, a coarse
# 45 deg sweep over phase and initial angle and a coarse 2 x 2 x 2 x 2 sweep over the
# steer-by-wire speed law set beside it: plots, indices, study/README.md.
study: fmu
	$(HARNESS) $(PYTHON) -m steering_harness study --out study --sweep-step 45

# The full 18 x 18 sweep over phase and initial angle (about 100 s on 2 idle cores),
# cached per point in study/sweep/points: an interrupted run resumes. Prints its wall time.
sweep: fmu
	@start=$$(date +%s.%N); \
	$(HARNESS) $(PYTHON) -m steering_harness sweep --step 10 --out study/sweep && \
	awk -v s=$$start -v e=$$(date +%s.%N) 'BEGIN { printf "make sweep: %.1f s wall\n", e - s }'

# The full sweep over the speed-dependent steer-by-wire law (4 x 4 x 4 x 4 less the 48 designs whose
# blend does not start below its end: 208, with the baseline sbw-speed and the lines through it 223
# designs), cached in study/sweep_law/points, then its recommended law beside the full joint sweep's
# best phasing (make sweep, cached after its first run) and the presets in study/law_comparison.
# Prints its wall time.
sweep-law: sweep
	@start=$$(date +%s.%N); \
	$(HARNESS) $(PYTHON) -m steering_harness sweep --space sbw-speed-law --out study/sweep_law && \
	$(HARNESS) $(PYTHON) -m steering_harness law-comparison --law-sweep study/sweep_law --joint-sweep study/sweep \
		--out study/law_comparison && \
	awk -v s=$$start -v e=$$(date +%s.%N) 'BEGIN { printf "make sweep-law: %.1f s wall\n", e - s }'

test: fmu test-rust test-python test-win64 memcheck

# The feature builds (and so tests) the documentation page's figures program too.
test-rust:
	cargo test --features documentation-figures

test-python:
	$(HARNESS) $(PYTHON) -m pytest tests/python harness/tests -q

# The swept sine through binaries/win64/SteeringSystem.dll under wine against linux64.
test-win64: fmu
	bash tests/win64/run.sh $(FMU)

# The fuzzer and 10,000 instantiate/free cycles under valgrind memcheck.
memcheck:
	bash scripts/memcheck.sh

bench: fmu
	cargo bench --bench do_step

# The master loop with the Python vehicle against the bare fmpy calls.
bench-python: fmu
	$(HARNESS) $(PYTHON) harness/bench_master.py

# SteeringSystem.fmu through fmpy against a trivial Van der Pol FMU of our own
# (benches/trivial_fmu, built and packed by the script): cost per step and the ratio.
bench-fmpy: fmu
	$(PYTHON) scripts/bench_fmpy.py

clean:
	cargo clean
