# First command: make run. Second: make test. (`make setup` alone builds .venv/.)
# `make docs` builds the documentation site into docs/_build/html (warnings are errors).
# make image: the container image on the plain Debian base (podman or docker, docker/image.sh);
# make image-test: that image built and tested against a run outside it (docker/image_test.sh).
VENV := .venv/bin

.PHONY: setup run test lint format check docs docs-deps reproduce-quick image image-test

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

# The docs extra (Sphinx, MyST, sphinx-argparse, furo) is installed on first use, so a
# fresh clone needs only `make docs`. -E rereads every page: the reference pages are
# generated from the installed package, which Sphinx's cache does not watch.
docs-deps: setup
	@$(VENV)/python -c "import sphinx, myst_parser, sphinxarg, furo" 2>/dev/null \
		|| $(VENV)/python -m pip install --progress-bar off -q -e ".[docs]"

docs: docs-deps
	$(VENV)/python -m sphinx -b html -E -W --keep-going -q docs docs/_build/html
	$(VENV)/python docs/tools/check_links.py docs/_build/html

# Rerun the docs' fast numbers (the 1D scenes and the bulk strip, 2-3 min) and fail
# where one drifts beyond its stated tolerance.
reproduce-quick: setup
	$(VENV)/python docs/tools/reproduce_quick.py

image:
	docker/image.sh

image-test: setup
	docker/image_test.sh
