# A conformal curved-tile structure (paper Sec. 4.5, Algorithm 5): a horn that grows like a shell.
# Tile 1 is the cone from the apex over the planar crease y1 (in the plane z = 0), cut by the
# tilted plane of normal b0 through apex + 0.7 (y1(s1) - apex) (the crease y0); tile 2 is its
# mirror image in the crease's plane, and the dilatation eta = 1.6 with the rotation the two
# planes make places each next copy: g = (eta R | (I - eta R) c).  On the flat sheet the copies
# are homothetic bands of one flat cone; its apex, the accumulation point, is cut out.
# copy_thickness: scaled (copy p is eta^p h thick, the elasticity scaling law: it stores eta^(3p)
# times the cell's energy) or uniform (one sheet: the bending energy is scale-invariant, every
# copy stores the cell's energy); curvefold energy reports both.
material: {modulus: 1.0, thickness: 0.01}
structure:
  group: conformal
  copies: 6
  eta: 1.6
  copy_thickness: scaled
  cell:
    s: [0, 1]
    plane: {origin: [0, 0, 0], axes: [[1, 0, 0], [0, 1, 0]]}
    crease: {x: "s - 0.5", y: "0.2*sin(pi*s)"}
    apex: [0, -0.5, 0.6]
    cut: {normal: [0.15, 0, 1], at: 0.7}
