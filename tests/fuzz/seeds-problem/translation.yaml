# A periodic curved-tile sheet (paper Sec. 4.3, Algorithm 3): the unit cell is two cylindrical
# tiles meeting at a curved crease. Tile 1 has the ruling (cylinder axis) `ruling` and the normal
# n1(s) = cos(angle) reference + sin(angle) (ruling x reference); tile 2's normal starts at
# `angle_start` and turns as the developability condition (n1 x n2).(n1' + n2') = 0 demands. The
# crease follows n1 x n2; the cells repeat along v2 t2 - v1 t1 (and along the crease, copies[1]).
material: {modulus: 1.0, thickness: 0.02}
structure:
  group: translation
  copies: [5, 2]
  cell:
    s: [0, 1.5]
    tile1: {ruling: [0, 0, 1], reference: [1, 0, 0], angle: "0.7 + 0.4*s + 0.1*sin(3*s)", length: 0.5}
    tile2: {ruling: [1, 0, 0], reference: [0, 1, 0], angle_start: 0.8, length: 0.4}
