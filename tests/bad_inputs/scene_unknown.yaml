# expect: scene: unknown scene, expected one of fracture, .*\(got 'pinball'\)
scene: pinball
output: {}
