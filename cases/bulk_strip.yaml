# Bulk solid (no pores): the pure-shear-like fracture test of MODEL.md section 1.
# Half model of a strip H = 20 r high and L = 60 r long, pre-broken pre-crack of 10 r on the
# symmetry line. Each hold stretch is its own simulation from the undeformed state;
# G = W_eff H; Gamma_0 from the linear fit G = Gamma_0 + c v over the levels that ran
# steadily. Analytic bulk value 2.0268 r Wc, approached as size_band -> 0: at 0.5 r this mesh
# gives about 1.3x (the excess is made at the crack tip; see README, "Crack-band resolution").
#
# Hold levels: at size_band 0.5 the effective toughness is about 2.6 r Wc, so 1.7
# (G = 2.47) arrests and is reported as such, not fitted; 1.8-2.0 run at v of about 0.8-2.9.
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
  hold_stretches: [1.7, 1.8, 1.85, 1.9, 2.0]
# Solver: P1P1, monolithic bound-constrained Newton, linear predictor (the defaults), with
# a looser Newton tolerance and a lower step target than the defaults: rtol 1e-4 (default
# 1e-9) and target_iterations 3 (default 5). On docs/bench's quick strip at 0.5 and 0.354 r
# they took 1.36x and 1.48x less wall time than the defaults, run one after the other, with
# 2.4-2.6 Newton iterations a step against 3.4-3.6, fewer rejected steps, and Gamma_0 within
# 0.3 %, inside the fit errors (docs/bench, "Newton tolerance ... adopted"). On the chart
# of this strip P1P1 is the fastest at every error reached, and P2P1 at 0.5 r is dominated
# by P1P1 at 0.25 r. Staggered minimisation took 3.9x as long for the same Gamma_0 (at its
# loosest tolerance that keeps it, 1e-3; 12.9x at its default 1e-6), and the
# linear predictor needs 10-16 % fewer factorisations than the constant one. Accuracy
# comes from the band size (softfoam converge; README, "Crack-band resolution"), not the
# element.
solver:
  rtol: 1.0e-4
  target_iterations: 3
output:
  field_interval: 10.0
