"""Compiler flags for the form kernels of every model (and the mirror cell's).

Measured with benchmarks/assembly.py on the default honeycomb (24k dofs, 8.9k cells, one
rank; docs/performance.md, "What was measured and not adopted", its last item, and
docs/results/assembly/):
- The kernels of finite-strain energies are chains of divisions, powers and logarithms.
  -funsafe-math-optimizations (reassociation, reciprocals) with -fno-math-errno lets the C
  compiler vectorise them: residual 5.6 -> 2.3 ms, strain energy 3.1 -> 0.8 ms, and with
  the CSR route the Jacobian 26.8 ms. It keeps IEEE infinities and NaN (not
  -ffinite-math-only, which -ffast-math adds), so a state that overflows still reads as
  non-finite and its step is rejected.
"""

JIT_OPTIONS = {
    "cffi_extra_compile_args": ["-O2", "-g0", "-funsafe-math-optimizations", "-fno-math-errno"]
}
