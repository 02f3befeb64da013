# A torsion vary along s quadr(so.3, thickness: 1.0e-3}
crease:
  s: [1, 23333333333333333333333333333333333333333333333333333333333333333333333]
  reference: {kappa0: "0.6 + 0.2*s", start: [0, 0], heading_deg: 0}
  folded: {kappa: "2.5 + 0.3*sin(2*s) + 0.2*t", tau: "0.4*cos(s)*t"}
tiles:
  left:  {boundary: {constant: {length: 0.3}}}
  right: {boundary: [{line: {point: [0, -0.5], direction: [1, 0]}}, {circle: {center: [0, 0.5], radius: 1.2}}]}
branch: A
t: 1
