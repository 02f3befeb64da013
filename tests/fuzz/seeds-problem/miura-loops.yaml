# A curved Miura vertex whose rulings close into loops around it (paper Sec. 5, Algorithm 6):
# four creases leave the vertex, the points of the creases with the same s are joined by the
# tiles' straight rulings, the creases are space curves and the tiles bend as general
# developables.  The vertex starts as a straight-crease (degree-4) vertex, its tangent cone, and
# curves as the bending grows along s.
material:
  modulus: 1
  thickness: 0.01
vertex:
  loops:
    sectors: [1.0, 1.7, 1.5]      # flat angles of tiles 1..3 at the vertex (rad); tile 4 gets 2 pi minus their sum
    fold: 0.8                     # the tangent cone's fold angle at crease 2 (rad); creases 1, 3, 4 follow
    branch: 1                     # 1 or -1: the two sides on which crease 4 closes the cone
    speeds: [1, "1 + 0.2*s", 1.3, "1 - 0.1*s"]   # |y_k'| of the four creases (s is the parameter of the loops)
    bending: "0.3 + 0.2*s"        # how fast tile 1's normal turns about its rulings (rad per unit s)
    length: 1                     # s in [0, length]
