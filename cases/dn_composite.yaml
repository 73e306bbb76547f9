# Fabric-mesh / VHB-tape double-network composite, the 1D shear-lag model (chapter 3,
# Eqs. 3.1-3.4, Figs. 3.10-3.11), for mesh-to-tape ratios 2:3 to 1:5. Cost: seconds.
# Page: docs/examples/composites.md (model: docs/scenes/dn_composite.md).
scene: dn_composite
mesh:
  stiffness: 1170.0        # k, N/m (tensile stiffness of one mesh layer, per width)
  strength: 420.0          # f*, N/m (membrane force at rupture)
tape:
  shear_modulus: 38.0e3    # mu, Pa (VHB 4910, neo-Hookean)
  strength: 0.26e6         # nominal stress at which the tape breaks, Pa
  layer_thickness: 1.0e-3  # one tape layer, m
sliding:
  fit: 0.01                # alpha L_s / D, the source's fit of the plateau (Fig. 3.10)
  shape_factor: 0.1666666666666667  # alpha = 1/6 (linear force transfer, modulus 3 mu)
  sample_length: 0.05      # D, m (gauge length); tau = f* / ((fit / alpha) D) = 140 kPa
  # stress: 140.0e3        # or set tau directly, Pa
composite:
  ratios: ["2:3", "1:2", "1:3", "1:4", "1:5"]   # mesh-to-tape a:b, H = (b/a) mm
curves:
  stage_iii_points: 200
output: {}
