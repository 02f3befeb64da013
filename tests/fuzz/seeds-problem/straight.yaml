# A crease with a straight segment (issue #22, the paper's Fig. continuous_normal, Sec. 3): on
# s in [-1, 0] the folded crease is straight (kappa = 0) and was straight on the sheet
# (kappa0 = 0), so both tiles are planar there; on (0, 1] the crease curves with
# kappa0/kappa = 1/2 (gamma = pi/6) and tau/kappa = 1/4.  The planes of the two tiles meet along
# the segment at the fold angle of the curved part's first ruling, and store no energy: the
# total is the energy of the crease cut to s in [0, 1] (tests/test_straight.c).
# `curvefold energy` reports the segment (text: "straight segment", --json: "straight").
material: {modulus: 1.0, thickness: 1.0}
crease:
  s: [-1, 1]
  reference: {kappa0: "0.6*max(s, 0)^3", start: [0, 0], heading_deg: 0}
  folded: {kappa: "1.2*max(s, 0)^3", tau: "0.3*max(s, 0)^3"}
tiles:
  left:  {boundary: {line: {point: [0, 0.5], direction: [1, 0]}}}
  right: {boundary: {line: {point: [0, -0.5], direction: [1, 0]}}}
branch: A
t: 1
