# A curved Miura sheet that folds: four creases drawn on the flat sheet as circular arcs (their
# curvatures against arc length) leave a vertex at the sector angles; folding it, the tiles bend
# and the rulings close into loops around the vertex (paper Sec. 5, Algorithm 6).  `fold` (the
# fold angle of crease 2 at the vertex) moves this one sheet: the bending and the creases' speeds
# are solved so that the folded creases develop onto these arcs, so
#   curvefold path problems/miura-sheet.yaml --key vertex.loops.fold=0.05:0.7
# is the sheet's folding motion and the energy it stores along it.
material:
  modulus: 1
  thickness: 0.01
vertex:
  loops:
    sectors: [1.0, 1.7, 1.5]      # flat angles of tiles 1..3 at the vertex (rad); tile 4 gets 2 pi minus their sum
    fold: 0.5                     # the fold angle at crease 2 (rad): the folding motion's parameter
    branch: 1
    flat: [0.1, 0.6, 0.15, -0.6]  # the flat creases' curvatures against their arc length (> 0: turning counterclockwise)
    length: 1                     # crease 1's arc length
