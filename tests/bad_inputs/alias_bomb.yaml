# expect: refused at line \d+: the document expands to more than 100000 nodes
lol: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]
l0: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]
l1: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]
l2: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c]
l3: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d]
l4: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e]
l5: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f]
l6: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g]
l7: &i [*h, *h, *h, *h, *h, *h, *h, *h, *h]
geometry:
  kind: bulk_strip
  height: 8.0
  length: 20.0
  precrack_length: 4.0
mesh:
  size_band: 0.5
  band_half_height: 2.0
  size_far: 2.0
  transition: 3.0
material: {}
loading:
  hold_stretches: [1.8, 2.3]
  ramp_time: 0.5
  max_time: 60.0
solver: {}
output:
  field_interval: 2.0
