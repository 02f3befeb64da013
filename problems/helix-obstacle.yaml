# A folding path that must go around an obstacle.  The quarter-annulus crease (length pi/2)
# is folded from (kappa, tau) = (4.5, 0.6) at t = 0 to (4.5, -0.6) at t = 1.  With
# omega = sqrt(kappa^2 + tau^2) >= 4 the crease, a helix, makes more than one turn, and near
# tau = 0 its turns come closer than the gap (1 % of its length): the straight path in
# (kappa, tau) passes through that region; the optimal path goes around it, through omega < 4.
material: {modulus: 1.0, thickness: 1.0}
crease:
  s: [0, 1.5707963267948966]
  reference: {kappa0: 1, start: [1, 0], heading_deg: 90}
  folded: {kappa: 4.5, tau: "0.6 - 1.2*t"}
tiles:
  left:  {boundary: {circle: {center: [0, 0], radius: 0.5}}}
  right: {boundary: {circle: {center: [0, 0], radius: 1.5}}}
branch: A
t: 1
