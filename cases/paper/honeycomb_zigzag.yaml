# Tall version of cases/honeycomb_zigzag.yaml for a cluster (mpirun -n 64 softfoam run
# cases/paper/honeycomb_zigzag.yaml): the same lattice, mesh and solver on a reduced strip
# of 32 rows (H = 403 r): the lattice resolved in 4 rows along the crack line from 4 cells
# behind the pre-crack's tip, a fitted continuum above (docs/theory/reduced_strip.md).
# The pre-crack is as long as the strip is high (a shorter one starts no crack on tall
# strips), and 40 cells lie ahead of it: the crack speeds up over the last 0.2-0.3 H before
# the far end, which 20 cells (145 r) do not clear at 32 rows. Not shown size-independent:
# at the source's discretisation Gamma_0 grows 8.7 % a doubling of H from 8 to 16 rows
# and 6.6 % from 16 to 32 (0.711 +- 0.010 r Wc on this strip from three levels; G at a
# common speed +7.2 %; docs/strip_size.md, "The zigzag honeycomb's height study"). At that
# mesh G = 0.91 and 1.01 ran steadily here (v = 4.8, 7.0; 85-92 min a level, serial, with
# the steady window at 0.3-0.7 and loading.stop_before_end = 75), 0.81 at v = 2.28 (76 min,
# flagged unsteady, far/near 1.13). G = 1.0 started a crack on
# the 52-cell strip at this mesh (2026-12-22: v from 6.8 down to 4.1 after five ligaments);
# 1.1 and 1.2 have not been run. Its 20-cell twin took about 180 s a time unit on one core
# of the development machine. Page: docs/examples/honeycomb.md.
name: honeycomb_zigzag_paper
geometry:
  kind: honeycomb_zigzag
  ligament_length: 4.2
  volume_fraction: 0.09
  fillet_radius: 1.0
  cells_x: 72
  cells_y: 32
  precrack_cells: 32
  half_model: true
  resolved_rows: 4
  resolved_behind: 4
mesh:
  band_half_height: 2.0      # 3 elements across the walls within 2 r of the crack line
  elements_across: 3.0
  elements_across_far: 1.5
material:
  shear_modulus: 0.2
  bulk_modulus: 200.0
  viscosity: 1.0e-4
loading:
  hold_G: [1.0, 1.1, 1.2]
  max_time: 1000.0
  arrest_time: 60.0          # a slow crack here takes 10-20 time units per cell
solver:
  time_scheme: bdf2
  error_tolerance: 5.0e-3
  rtol: 1.0e-4
  target_iterations: 3
output:
  field_interval: 20.0
