# Magnet-chain double-network composite (chapter 4, Eqs. 4.1-4.8): 20 cells in series,
# loaded and unloaded under imposed stretch (the sawtooth and the hysteresis loop).
# Cost: seconds. Page: docs/examples/composites.md.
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
