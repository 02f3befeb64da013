# A curved Miura vertex with ruling loops as the unit cell of a doubly periodic sheet (paper Sec. 5,
# Fig. 4fold_helical): the translations of the flat sheet tile it with copies of the cell, two
# commuting screws (a helical group) place the folded copies.  The cell ends at its outer loop
# (s = length), whose corners are the creases' ends: on the sheet a parallelogram (cell.fit scales
# speeds 2 and 3 until it is one); folded, the screws g_A and g_B take its sides onto the opposite
# sides.  The axis is one of a family (an angle about the loop's half-turn line); `smooth` picks
# the one whose cells meet without a fold across their sides: the sheet's only creases are the
# curved ones, meeting four at a time at the cells' vertices and corners.
material: {modulus: 1, thickness: 0.01}
vertex:
  loops:
    sectors: [1.0, 1.7, 1.5]      # flat angles of tiles 1..3 at the vertex (rad); tile 4 gets 2 pi minus their sum
    fold: 0.3                     # the tangent cone's fold angle at crease 2 (rad)
    branch: 1
    speeds: [1, 1, 0.815, 0.566]  # the creases' speeds; 2 and 3 are scaled by cell.fit
    bending: 0.1                  # how fast tile 1's normal turns about its rulings (rad per unit s)
    length: 1
    cell:
      copies: [4, 3]              # cells along g_A (crease 1's end to crease 4's) and g_B (crease 1's end to crease 2's)
      fit: [2, 3]                 # the speeds scaled until the flat outer loop is a parallelogram
      axis: smooth                # or an angle (rad) about the loop's half-turn line, from the side crease 1 -> crease 4
