# Bulk solid (no pores) in the pure-shear fracture test: half of a strip H = 20 r high and
# L = 60 r long, pre-broken pre-crack 10 r; five hold stretches, each its own simulation.
# Cost here: about 85 s on one core (2 555 cells). Gamma_0 about 2.45 r Wc at this mesh,
# 21 % above the analytic 2.0268 (the excess is made at the crack tip and falls with h).
# Not size-independent: at equal crack speed G grows 2-5 % a doubling of H from 10 to 80 r
# with no levelling off (`softfoam converge --heights`, docs/strip_size.md).
# In the slow limit the strip's own Gamma_0 is known exactly (the wake column, a 1D
# problem, docs/steady_state.md): 1.9985 r Wc on this 20 r strip, -1.4 % against 2.0268
# (an infinitely tall strip's), 1.9852 at H = 10 r, 2.0071 at 40 r, 2.0100 at 80 r.
# Page: docs/examples/bulk_strip.md; why these solver settings: docs/performance.md.
name: bulk_strip
geometry:
  kind: bulk_strip
  height: 20.0
  length: 60.0
  precrack_length: 10.0
  half_model: true
mesh:
  size_band: 0.5
  band_half_height: 3.0
  size_far: 4.0
material:
  shear_modulus: 0.2
  bulk_modulus: 200.0
  viscosity: 1.0e-4
loading:
  # 1.7 arrests at this mesh (reported, not fitted); 1.8-2.0 run at v of about 0.8-2.7
  hold_stretches: [1.7, 1.8, 1.85, 1.9, 2.0]
# P1P1 with pressure stabilisation, BDF2, loose Newton: fastest at each error (docs/performance.md)
solver:
  pressure_stabilisation: 0.1
  time_scheme: bdf2
  rtol: 1.0e-4
  target_iterations: 3
output:
  field_interval: 10.0
