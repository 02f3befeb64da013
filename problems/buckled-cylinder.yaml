# A thin-walled cylinder buckled under axial compression (paper Sec. 7): a circle group of order 8
# (Algorithm 2) applied to a cell whose crease is one period of a sinusoid (the buckle edge),
# stacked 3 periods along the axis. Both tiles are cylindrical; their rulings are horizontal.
# curvefold energy reports the exact stored energy, the shortening Delta L / L and the paper's
# mid-line estimate beside it.
material: {modulus: 1.0, thickness: 0.01}
structure:
  group: circle
  order: 8
  copies: [8, 3]
  cell:
    s: [0, 1]
    plane: {origin: [0, 0, 0], axes: [[1, 0, 0], [0, 0, 1]]}
    crease: {x: "0.1*sin(2*pi*s)", y: "s"}
    ruling: [0.36235775447667357, 0.93203908596722629, 0]
    offsets: [0.3, 0.3]
