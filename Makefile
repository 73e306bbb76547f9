# First command: make run. Second: make test. (`make setup` alone builds .venv/.)
# make image: the container image on the plain Debian base (podman or docker, docker/image.sh);
# make image-test: that image built and tested against a run outside it (docker/image_test.sh).
VENV := .venv/bin

.PHONY: setup run test check image image-test

setup:
	./setup.sh

run: setup
	$(VENV)/softfoam run cases/honeycomb_zigzag.yaml

test: setup
	$(VENV)/python -m pytest -q tests
	$(VENV)/mpiexec -n 2 $(VENV)/python -m mpi4py -m pytest -q -m mpi tests/mpi

check: test

image:
	docker/image.sh

image-test: setup
	docker/image_test.sh
