"""The benchmark and study scripts: run as `python benchmarks/NAME.py` or
`python -m benchmarks.NAME` from the repository root; importable as `benchmarks.NAME`."""
