# Triangular cells (Fig. 2.7): l = 4.2 r, 9 % solid, fillets 0.4 r; a small strip (12 x 3
# cells), hold levels from `softfoam effective`. Cost: its 0.11 r walls at 3 elements
# across make 924k dofs; serially its first ramp steps were 3e-5 long (MUMPS's working
# space raised twice), hours a level at least (2026-12-24, stopped after 6 min): a cluster
# case. The Fig. 2.7 triangle that runs here is sweeps/fig2_7_small.yaml's (20 %, 0.5
# elements across, 31k dofs, 3-8 min a level). Full size: cases/paper/triangle.yaml.
# Page: docs/examples/honeycomb.md (all straight-ligament lattices).
# Its horizontal walls buckle in the strip, where the mirror cell holds them straight, so
# G = W_eff H overstates what the strip holds (the run warns; Fig. 2.7's 20 % triangle at
# the source's mesh: 3-5 %, docs/theory/reduced_strip.md); read Gamma_0 from the energy
# the strip releases (gamma_0_released). Not size-independent: this 9 % cell's height
# effect is not measured; the 20 % triangle's, by the energy released, is -1.8 % from 4
# to 8 rows at slow cracks (docs/verification/chapter2.md).
name: triangle
geometry:
  kind: triangle
  ligament_length: 4.2
  volume_fraction: 0.09
  fillet_radius: 0.4  # the largest below the 0.409 r that fits these pores
  cells_x: 12
  cells_y: 3
  precrack_cells: 2
  half_model: false
mesh:
  band_half_height: 2.0
material: {}
loading:
  hold_stretches: [3.2, 3.3, 3.5]
  max_time: 150.0
  arrest_time: 60.0
# the schema defaults (the zigzag's faster settings were not measured here)
solver: {}
output:
  field_interval: 5.0
