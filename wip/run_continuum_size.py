"""Run a reduced-strip case with the continuum's element size scaled (an experiment: the
size is not a case key). python wip/run_continuum_size.py FACTOR CASE [--set ...];
give the case its own mesh.cache_dir (the cache key does not see the size)."""
import sys

from softfoam_app.geometry import lattice

factor = float(sys.argv.pop(1))
original = lattice.continuum_size
lattice.continuum_size = lambda geometry, mesh: factor * original(geometry, mesh)

from softfoam_app import cli  # noqa: E402

sys.argv = ["softfoam", "run", *sys.argv[1:]]
sys.exit(cli.main())
