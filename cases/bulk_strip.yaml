# Bulk solid (no pores): the pure-shear-like fracture test of MODEL.md section 1.
# Half model of a strip H = 20 r high and L = 60 r long, pre-broken pre-crack of 10 r on the
# symmetry line. Each hold stretch is its own simulation from the undeformed state;
# G = W_eff H; Gamma_0 from the linear fit G = Gamma_0 + c v over the levels that ran
# steadily. Analytic bulk value 2.0268 r Wc, approached as size_band -> 0: at 0.5 r this mesh
# gives about 1.21x (1.24x without the pressure stabilisation below; the excess is made at
# the crack tip; see README, "Crack-band resolution").
#
# Hold levels: at size_band 0.5 the effective toughness is about 2.48 r Wc, so 1.7
# (G = 2.47) arrests and is reported as such, not fitted; 1.8-2.0 run at v of about 0.8-2.7.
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
# Solver: P1P1 with the Brezzi-Pitkaranta pressure stabilisation 0.1 (default 0), monolithic
# bound-constrained Newton, linear predictor (the defaults), with BDF2 in time, a looser
# Newton tolerance and a lower step target than the defaults. The stabilisation (session 12,
# docs/bench "Pressure-stabilised P1P1 on the bulk strip") removes every rejected step at
# 0.5 and 0.354 r (8 and 4 before; 3 of 496 at 0.25 r against 9 of 527), takes 25 % fewer
# Newton iterations and 1.2x less wall time at 0.5 r (1.07-1.08x at 0.354 and 0.25 r), and
# gives a lower Gamma_0 at every size (+27.9 %, +13.1 %, +4.2 % against +32.0 %, +15.5 %,
# +6.4 % at 0.5, 0.354, 0.25 r; docs/bench/quick_s12):
# part of the unstabilised excess is the pressure checkerboard at the tip. Values 0.03-1
# gave the same steps within 2 %. Extrapolation from three sizes (softfoam converge; README,
# "The bulk strip's Gamma_0") lands closer without it on the short strip (-0.05 % against
# -0.79 %), so that command sets it to 0. The other settings:
# time_scheme bdf2 (default euler), rtol 1e-4 (default 1e-9) and target_iterations 3
# (default 5). BDF2 took 0.84x the wall time of backward Euler on docs/bench's quick strip
# at 0.5 r, with 8 rejected steps against 12 and the crack speeds within 2.5 % of the
# time-converged answer against 6.3 % (docs/bench, "Time discretisation and step
# control"); the local-error step control (error_tolerance) gets the rejected steps under
# 1 % here only at 1.6x the wall time, so it is off. rtol 1e-4 and target 3 took 1.36x
# and 1.48x less wall time than 1e-9 and 5 at 0.5 and 0.354 r, with 2.4-2.6 Newton
# iterations a step against 3.4-3.6 and Gamma_0 within 0.3 %, inside the fit errors
# (docs/bench, "Newton tolerance ... adopted"). On the chart of this strip P1P1 is the
# fastest at every error reached, and P2P1 at 0.5 r is dominated by P1P1 at 0.25 r.
# Staggered minimisation took 3.9x as long for the same Gamma_0 (at its loosest tolerance
# that keeps it, 1e-3; 12.9x at its default 1e-6), and the linear predictor needs 10-16 %
# fewer factorisations than the constant one. Accuracy comes from the band size
# (softfoam converge; README, "Crack-band resolution"), not the element.
solver:
  pressure_stabilisation: 0.1
  time_scheme: bdf2
  rtol: 1.0e-4
  target_iterations: 3
output:
  field_interval: 10.0
