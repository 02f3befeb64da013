material: {modulus: 2.0, thickness: 0.5}
crease:
  s: [0, 1.5707963267948966]
  reference: {kappa0: 1, start: [1, 0], heading_deg: 90}
  folded: {kappa: "1 + t", tau: "0.3*t"}
tiles:
  left:  {boundary: {circle: {center: [0, 0], radius: 0.5}}, thickness: {bernstein: [1.2, 0.8, 1.0]}}
  right: {boundary: {circle: {center: [0, 0], radius: 1.5}}, thickness: {sheet: "1 + 0.1*x*y"}}
t: 1
