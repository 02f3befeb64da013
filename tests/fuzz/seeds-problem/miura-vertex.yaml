# A curved Miura vertex (paper Sec. 5, Theorem 5.1): four curved creases meet at a point of a sheet
# whose tiles are cylinders.  The sheet is bent along the directrix y = 0.3 (1 - cos s) (its rulings
# run along z); every crease is planar, its plane through the vertex and the common line `axis`,
# and crossing a crease reflects the sheet in that plane (the planar crease's fold).  Three
# crease directions on the flat sheet are given (radians from the directrix's direction); the
# fourth is adjusted from its guess until the sheet closes around the vertex: P1 P2 P3 P4 = I.
material: {modulus: 1.0, thickness: 0.01}
vertex:
  sheet:
    plane: {origin: [0, 0, 0], axes: [[1, 0, 0], [0, 1, 0]]}
    directrix: {x: "s", y: "0.3*(1 - cos(s))"}
    s: [-1, 1]
    at: 0
    width: 1.2
  axis: [0, -0.3, 1]
  creases:
    - {direction: -0.6}
    - {direction: 0.1}
    - {direction: 0.6}
    - {direction: 3.14, adjust: true}
