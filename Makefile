# The two commands of the README: `make study` (the main job) and `make test` (every test).
# Both start with `setup`, which installs only what is missing.

PYTHON := .venv/bin/python
FMU := target/fmu/SteeringSystem.fmu

.PHONY: setup fmu study test test-rust test-python memcheck bench clean

setup:
	bash scripts/setup.sh

# build.rs packages the .fmu as part of the release build.
fmu: setup
	cargo build --release

study: fmu
	$(PYTHON) scripts/first_look.py $(FMU)

test: fmu test-rust test-python memcheck

test-rust:
	cargo test

test-python:
	$(PYTHON) -m pytest tests/python -q

# The fuzzer and 10,000 instantiate/free cycles under valgrind memcheck.
memcheck:
	bash scripts/memcheck.sh

bench: fmu
	cargo bench --bench do_step

clean:
	cargo clean
