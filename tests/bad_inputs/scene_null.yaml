# expect: scene: unknown scene.*\(got None\)
scene:
output: {}
