# expect: (scene: magnet_chain is not available in this installation|output\.folder: unknown key)
scene: magnet_chain
output: {folder: x}
