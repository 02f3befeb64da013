# A crease whose curvature grows along s while it folds: gamma = asin(kappa0/kappa) varies along
# the crease (gamma' != 0), so the two branches (A, B) of Theorem 3.1 store different energies.
# With a uniform sheet branch A is the cheaper one; `curvefold design --target-branch B` finds the
# thickness that makes the sheet prefer B along the whole folding t = 0..1.
material: {modulus: 1.0, thickness: 1.0}
crease:
  s: [0, 1.5707963267948966]
  reference: {kappa0: 1, start: [1, 0], heading_deg: 90}
  folded: {kappa: "1 + t*(1 + 0.6*s)", tau: "0.6*t"}
tiles:
  left:  {boundary: {circle: {center: [0, 0], radius: 0.6}}}
  right: {boundary: {circle: {center: [0, 0], radius: 1.4}}}
branch: A
t: 1
