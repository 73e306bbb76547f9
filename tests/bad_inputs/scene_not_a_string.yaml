# expect: scene: unknown scene.*\(got \['uniaxial'\]\)
scene: [uniaxial]
output: {}
