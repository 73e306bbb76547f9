# expect: (scene: uniaxial is not available in this installation \(cannot import softfoam_app\.scenes\.dn_uniaxial|bogus: unknown key)
scene: uniaxial
bogus: 1
output: {}
