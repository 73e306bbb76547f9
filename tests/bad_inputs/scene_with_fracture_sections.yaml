# expect: (scene: dn_composite is not available in this installation|geometry: unknown key)
scene: dn_composite
geometry:
  kind: bulk_strip
  height: 8.0
  length: 20.0
  precrack_length: 4.0
output: {}
