# A disc folded with circle groups on both the sheet and the folded state (paper Sec. 4.4,
# Algorithm 4): six cells around the centre, each two cylindrical tiles.  On the sheet the crease
# x1(s) is a wavy line from a hole around the centre (s1 = 0.2) to the rim; tile 1's straight
# rulings leave it at -1.3208 rad, tile 2's at +1.3208 rad, and the rulings of neighbouring tiles
# meet on the next crease, forming hexagonal loops around the centre.  Folded, every cell turns by
# 2 pi/6 about the axis: the loops stay horizontal (their rulings perpendicular to the axis), each
# rises to the height z(s) that keeps the tiles isometric, and the crease becomes a space curve.
# curvefold energy reports the folding root alpha, the rise and the exact energy.
material: {modulus: 1.0, thickness: 0.01}
parameters: {amp: 0.05}
structure:
  group: rotation
  order: 6
  cell:
    s: [0.2, 1]
    crease: {x: "s", y: "amp*sin(4*pi*s)"}
    rulings: [-1.320796, 1.320796]
