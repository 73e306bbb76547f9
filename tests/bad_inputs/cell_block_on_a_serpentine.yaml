# expect: mesh\.cell_block: a block of 2 x 2 mirror cells measures a lattice's W_eff; geometry\.kind 'serpentine' is none
geometry: {kind: serpentine, cells_x: 4, cells_y: 2}
mesh: {cell_block: 2}
material: {}
loading: {hold_stretches: [3.0], max_time: 60.0, arrest_time: 30.0}
solver: {}
output: {field_interval: 5.0}
