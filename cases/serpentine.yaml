# Serpentine foam (MODEL.md section 1, Figs. 2.8-2.10): square lattice of node spacing
# 18.8 r, walls 1 r thick, 75 % solid, 3 folds per ligament (the design is drawn in
# softfoam_app/geometry/serpentine.py and described in the README). At 75 % the serpentine
# width (= node block side) is w = 14.35 r, the slits are 0.82 r wide, the pitch 1.82 r.
# Half model on the crack line (a mirror line through the middle folds), pre-crack one cell.
# SMALL DOMAIN: 7 cells (131.6 r) long, 2 rows above the crack line (H = 75.2 r).
#
# Hold levels from W_eff of the mirror cell (benchmarks/serpentine_curve.py, same mesh):
#     stretch    W_eff/Wc   G = W_eff H   peak Ws0 - p(J-1) in the intact foam
#      3.00      0.00446      0.34         0.57 Wc
#      3.25      0.00748      0.56         0.72 Wc
#      3.50      0.01112      0.84         0.89 Wc
#      3.75      0.01531      1.15         1.07 Wc
# The folds straighten by a stretch of about 2.5; beyond about 3.65 the intact foam's folds
# pass the damage threshold Wc by themselves, so higher levels would break the strip
# everywhere, not at a crack tip. This is why G does NOT span the 20-40 r Wc near the
# source's Gamma_0 of about 25: this structure stores at most W_eff of about 0.014 Wc
# before its folds start to break, so G = 20-40 would need H of about 1500-3000 r; on this
# strip it would take stretches of about 10-14 (peak Ws0 10-22 Wc). The levels span G from
# about 0.3 to 1.2 r Wc instead, around the Lake-Thomas-like estimate (energy of one
# straightened ligament per cell width, under 1 r Wc).
# Measured (README, "Serpentine foam"): every level arrested without breaking a ligament
# beyond the pre-crack (112 s in all). Taller strips at the same stretches (G = W_eff H):
# 8 rows, G = 3.34 and 4.61, and 16 rows, G = 6.69 (418k dofs): still no crack growth.
# So this foam is not cracked at G up to 6.69 r Wc, 3.3 times the bulk solid's Gamma_0.
#
# stop_before_end 10 r: the last ligament on the crack line sits 9.4 r from the far end, so
# its rupture ends a level. arrest_time 150: ruptures come 18.8 r apart, so a crack at
# v = 0.13 r m Wc still counts as running.
name: serpentine
geometry:
  kind: serpentine
  cell_size: 18.8
  ligament_thickness: 1.0
  volume_fraction: 0.75
  folds: 3
  fillet_radius: 1.0
  cells_x: 7
  cells_y: 2
  precrack_cells: 1
  half_model: true
mesh:
  band_half_height: 2.5      # the whole crack-line ligament (|y| <= 2.22 r) at 3 elements across
  elements_across: 3.0
  elements_across_far: 1.5
  transition: 3.0
material: {}
loading:
  hold_stretches: [3.0, 3.25, 3.5, 3.75]
  max_time: 500.0
  arrest_time: 150.0
  stop_before_end: 10.0
# Solver: the schema defaults. cases/honeycomb_zigzag.yaml takes rtol 1e-4 and
# target_iterations 3, measured there and on the bulk strip (1.24-1.50x faster, the same
# Gamma_0); not measured on this lattice, so not taken here (--set solver.rtol=1e-4
# --set solver.target_iterations=3 to use them).
solver: {}
output:
  field_interval: 10.0
