# Hexagonal honeycomb, zigzag orientation (a horizontal crack cuts the vertical walls): the
# default README run. MODEL.md section 1, Figs. 2.3-2.5: l = 4.2 r, 9 % solid, every corner
# filleted with radius 1 r (walls 0.308 r thick), P1 for u, p and phi.
#
# SMALL DOMAIN, so that three hold levels finish within 10 minutes on a 2-core laptop:
# 8 cells long (58.2 r) and 2 rows above the crack line (H = 25.2 r), half model on the
# crack line (a mirror line of the zigzag lattice), pre-crack 2 cells. The full-size
# version for a cluster is cases/paper/honeycomb_zigzag.yaml. How much the small domain and
# the mesh change Gamma_0 is measured in README, "The default honeycomb run": the mesh is
# within 1 % of a 1.5x finer one, but the strip is too small to be free of size effects (a
# strip twice as long and high gives a 12 % higher Gamma_0; twice as high alone +10 %,
# twice as long alone -0.6 %). On strips 24 cells long, where the cracks run steadily,
# Gamma_0 is 0.58 on 4 rows and 0.65 on 8 rows against this case's 0.52: +12 % for each
# doubling of the height, not levelling off at 8 rows (docs/strip_size.md). Read this
# case's Gamma_0 as that of a 25 r high strip: compare trends and ratios, not absolutes.
#
# Hold levels: below a stretch of about 2.7 (G = 0.51 r Wc) the crack does not start within
# the hold; 2.75 runs slowly (v of about 0.5 r m Wc), 3.0 at about 6.6.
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
  hold_stretches: [2.75, 2.85, 3.0]
  max_time: 150.0
  arrest_time: 60.0          # a slow crack here takes 10-20 time units per cell
# Solver: P1P1, monolithic, linear predictor (the defaults), with BDF2 in time, steps sized
# by phi's local error estimate, a looser Newton tolerance and a lower step target than
# the defaults: time_scheme bdf2 (default euler), error_tolerance 5e-3 (default none),
# rtol 1e-4 (default 1e-9) and target_iterations 3 (default 5). Each rupture is a snap
# whose damage accelerates over a few steps: the error estimate shortens the steps before
# Newton fails, where the Newton target only reacts after. Measured on this case
# (docs/bench, "Time discretisation and step control"): 0.8 % of steps rejected against
# 6.4 % with euler and no error control, 2.2 Newton iterations a step against 3.0, 2.4
# LU factorisations per element length of crack advance against 3.3; on the tiny
# honeycomb, BDF2 with that control puts Gamma_0 within 0.3-0.9 % and the crack speeds
# within 2-7 % of the time-converged answer, where euler was 1.3 % and 19 % off. The
# rtol and target were measured before (1.33x less wall time than 1e-9 and 5, Gamma_0
# 0.25 % apart). On the tiny honeycomb of docs/bench, 2, 3 and 4 elements across a wall
# agree within their fit errors (2.5-3 %); this mesh is within 0.75 % of a 1.5x finer one
# and the coarse far field changes Gamma_0 by 0.23 % (README, "The default honeycomb
# run"). fixed_pattern (active_set) is 8 % faster on 2 ranks and 3-15 % slower on 1;
# lagged_lu (linear_solver) is slower here (docs/bench). Staggered minimisation with the
# same step control took 2.5x the wall time at staggered_tolerance 1e-3 and 3.3x at 1e-4,
# still with 1.7-1.9x the time-stepping error (docs/bench, "Monolithic against staggered
# on the honeycomb").
solver:
  time_scheme: bdf2
  error_tolerance: 5.0e-3
  rtol: 1.0e-4
  target_iterations: 3
output:
  field_interval: 5.0
