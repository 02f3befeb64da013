# Two flat sheets joined along one folded crease (paper Sec. 3, Fig. "general_case"; docs/THEORY.md
# section 2, "Two sheets").  The folded crease (kappa, tau) is shared; each tile is cut from its own
# sheet with its own reference crease: the left tile from a sheet where the crease is the unit
# circle (crease.reference, as in annulus.yaml), the right tile from a second sheet where the same
# crease is an arc of radius 2 bending the other way (tiles.right.reference).  Each tile folds
# isometrically from its own sheet and both meet along the one space curve.  Both tiles have a
# constant integrand (concentric boundaries), so the energy is exact; docs/THEORY.md section 4
# gives its closed form per tile.  The four branches: A, B, AB, BA.
material: {modulus: 1.0, thickness: 1.0}
crease:
  s: [0, 1.5707963267948966]
  reference: {kappa0: 1, start: [1, 0], heading_deg: 90}
  folded: {kappa: "1 + t", tau: "0.3*t"}
tiles:
  left: {boundary: {circle: {center: [0, 0], radius: 0.5}}}
  right:
    reference: {kappa0: -0.5}          # start and heading: crease.reference's
    boundary: {circle: {center: [3, 0], radius: 1.5}}
branch: A
t: 1
