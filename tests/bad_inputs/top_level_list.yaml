# expect: expected a mapping of sections .*\(got list\)
- geometry
- mesh
