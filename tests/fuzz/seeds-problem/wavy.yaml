# A crease whose folded curvature and torsion vary along s (so gamma' != 0): no closed form;
# the energy is checked in tests/test_surface.c against a finite-difference integral of the
# built surface.  The reference crease is a curve of curvature 0.6 + 0.2 s.
material: {young: 2.0e9, poisson: 0.3, thickness: 1.0e-3}
crease:
  s: [0, 2]
  reference: {kappa0: "0.6 + 0.2*s", start: [0, 0], heading_deg: 0}
  folded: {kappa: "1.5 + 0.3*sin(2*s) + 0.2*t", tau: "0.4*cos(s)*t"}
tiles:
  left:  {boundary: {constant: {length: 0.3}}}
  right: {boundary: [{line: {point: [0, -0.5], direction: [1, 0]}}, {circle: {center: [1, 0.5], radius: 1.2}}]}
branch: A
t: 1
