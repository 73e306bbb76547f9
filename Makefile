# First command: make run. Second: make test. (`make setup` alone builds .venv/.)
VENV := .venv/bin

.PHONY: setup run test check

setup:
	./setup.sh

run: setup
	$(VENV)/softfoam run cases/honeycomb_zigzag.yaml

test: setup
	$(VENV)/python -m pytest -q tests
	$(VENV)/mpiexec -n 2 $(VENV)/python -m mpi4py -m pytest -q -m mpi tests/mpi

check: test
