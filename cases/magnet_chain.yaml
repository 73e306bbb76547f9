# Magnet-chain DN composite (MODEL.md section 3, source chapter 4, Eqs. 4.1-4.8, Figs. 4.5-4.6):
# N unit cells in series, each a pair of dipolar magnets in parallel with a neo-Hookean PDMS
# spring, s(lambda) = (lambda - 1/2)^-4 + alpha (lambda - lambda^-2) in units of
# 3 mu0 m^2 / (2 pi A L^4) = 5.4 kPa. Quasi-static loading to max_stretch and unloading under
# imposed overall stretch: links open one at a time at the contact attraction s = 16 (the
# sawtooth plateau), and snap shut at the branch troughs on unloading (the hysteresis loop).
# Runs in about a second; see docs/dn_composite/magnet_chain.md for the numbers.
scene: magnet_chain
chain:
  cells: 20              # N unit cells in series
  alpha: 0.57            # matrix elasticity / magnetic attraction (26 % PDMS, mu = 3 kPa)
  strength_scatter: 0.0  # link strengths uniform in [1 - w, 1 + w]; 0 = identical magnets
  seed: 0
  stress_scale_kpa: 5.4
loading:
  max_stretch: 30.0      # beyond 28.07 every link is open (one cell back at s = 16)
  steps: 600             # Lambda values per leg; open/close events are added exactly
  unload: true
output: {}
