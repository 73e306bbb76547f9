# Bulk solid (no pores): pure-shear-like fracture test of MODEL.md section 1.
# Half model of a strip H = 20 r high and L = 60 r long, pre-broken pre-crack of 10 r on the
# symmetry line. Four hold levels, each its own simulation; G = W_eff H; Gamma_0 from the
# linear fit G = Gamma_0 + c v. Analytic bulk value: 2.0268 r Wc (reached as h -> 0).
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
  hold_stretches: [1.75, 1.8, 1.9, 2.0]
solver: {}
output:
  field_interval: 10.0
