# A helical curved-tile structure (paper Sec. 4.1, Algorithm 1; a curved-crease Kresling pattern):
# the cell is two triangle-like cylindrical tiles at a planar crease, cut by the planes through
# the crease's ends with normal b0 (tile 1) and b2 = -P1 b0 (tile 2). Two screws about the axis
# b0 x b1 place the copies; close: [2, 3] adjusts b0 (from the given start) until g1^2 g2^3 = I,
# so the sheet rolls up without a seam.
# `amp` is a named parameter: the crease's amplitude, a key of scans and paths (parameters.amp).
parameters: {amp: 0.15}
material: {modulus: 1.0, thickness: 0.01}
structure:
  group: helical
  copies: [2, 3]
  cell:
    s: [0, 1]
    plane: {origin: [0, 0, 0], axes: [[1, 0, 0], [0, 0, 1]]}
    crease: {x: "amp*sin(pi*s)", y: "s"}
    ruling: [0.36235775447667357, 0.93203908596722629, 0]
    cut: [0.2, -0.5, 0.8]
    close: [2, 3]
