# expect: loading\.treadmill_path: a treadmill shifts the fields by the lattice's cell width; geometry\.kind 'bulk_strip' is not a lattice
geometry: {kind: bulk_strip}
mesh: {}
material: {}
loading: {treadmill_path: 50.0}
solver: {}
output: {}
