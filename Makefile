# First command: make run. Second: make test. (`make setup` alone builds .venv/.)
VENV := .venv/bin

.PHONY: setup run test lint format check

setup:
	./setup.sh

run: setup
	$(VENV)/softfoam run cases/honeycomb_zigzag.yaml

test: setup
	$(VENV)/python -m pytest -q tests
	$(VENV)/mpiexec -n 2 $(VENV)/python -m mpi4py -m pytest -q -m mpi tests/mpi

# ruff's lint and format check (configured in pyproject.toml); `make format` rewrites.
lint: setup
	$(VENV)/ruff check .
	$(VENV)/ruff format --check .

format: setup
	$(VENV)/ruff format .
	$(VENV)/ruff check --fix .

check: lint test
