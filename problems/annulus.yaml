# The paper's worked example (Sec. 6.2, docs/THEORY.md section 4): a quarter annulus folded along
# the unit circle.  Closed form: total = (pi Em h^3 / 48) * E_eff with
# E_eff = K/2 log((r1^2 K - tau^2)/(r2^2 K - tau^2)), K = kappa^2 + tau^2 - 1.
# At t = 1 (kappa = 2, tau = 0): E_eff = 1.5 log 9, total = 0.21571201... (Em = h = 1).
material: {modulus: 1.0, thickness: 1.0}
crease:
  s: [0, 1.5707963267948966]
  reference: {kappa0: 1, start: [1, 0], heading_deg: 90}
  folded: {kappa: "1 + t", tau: "0"}
tiles:
  left:  {boundary: {circle: {center: [0, 0], radius: 0.5}}}
  right: {boundary: {circle: {center: [0, 0], radius: 1.5}}, thickness: 1.0}
branch: A
t: 1
