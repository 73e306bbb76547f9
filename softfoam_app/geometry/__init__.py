"""The strip's geometry: layout maths (lattice_layout, serpentine_layout: no schema, no gmsh),
the gmsh builders of each kind (bulk_strip, lattice, serpentine, external meshes) and the mesh
cache (cache.build_domain) that runs them on rank 0 and distributes the mesh."""
