# Zigzag honeycomb (a horizontal crack cuts the vertical walls): l = 4.2 r, 9 % solid,
# fillets 1 r (walls 0.308 r), half strip 8 cells long and 2 rows high (L = 58.2 r,
# H = 25.2 r), pre-crack 2 cells. The case `make run` runs. Cost here: 3-4 min on one core
# (23.7k dofs). Small strip: Gamma_0 (0.520 r Wc) grows about 12 % per doubling of the
# height through 8 rows; at the source's coarser mesh it grows 11 %, 9 % and 7 % a doubling
# from 4 to 32 rows (0.711 r Wc at 32 rows, H = 403 r), and G at equal crack speed 7 % a
# doubling from 8 to 32 (docs/strip_size.md): no height run here gives a size-independent
# Gamma_0, so compare trends, not absolutes; a 32-row reduced strip:
# cases/paper/honeycomb_zigzag.yaml.
# Page: docs/examples/honeycomb.md.
name: honeycomb_zigzag
geometry:
  kind: honeycomb_zigzag
  ligament_length: 4.2
  volume_fraction: 0.09
  fillet_radius: 1.0
  cells_x: 8
  cells_y: 2
  precrack_cells: 2
  half_model: true
mesh:
  band_half_height: 2.0      # 3 elements across the walls within 2 r of the crack line
  elements_across: 3.0
  elements_across_far: 1.5
material:
  shear_modulus: 0.2
  bulk_modulus: 200.0
  viscosity: 1.0e-4
loading:
  # below a stretch of about 2.7 the crack does not start within the hold
  hold_stretches: [2.75, 2.85, 3.0]
  max_time: 150.0
  arrest_time: 60.0          # a slow crack here takes 10-20 time units per cell
# BDF2 with the local-error step control and a loose Newton (docs/performance.md)
solver:
  time_scheme: bdf2
  error_tolerance: 5.0e-3
  rtol: 1.0e-4
  target_iterations: 3
output:
  field_interval: 5.0
