# problems/miura-cell.yaml's cell rolled up into a closed tube: `close` varies the tangent cone's
# fold and the bending's factor (Newton, each step refitting the speeds and the smooth axis) until
# g_A^1 g_B^-2 = I, i.e. g_A = g_B^2: the neighbour across a g_A side is the cell two steps along
# g_B, so one helical strip of cells, g_B^q (cell), covers the tube, its turns meeting smoothly.
material: {modulus: 1, thickness: 0.01}
vertex:
  loops:
    sectors: [1.0, 1.7, 1.5]
    fold: 0.3                     # the start; close varies it (the energy prints the value found)
    branch: 1
    speeds: [1, 1, 0.815, 0.566]
    bending: 0.1                  # times the factor close finds
    length: 1
    cell:
      copies: [1, 16]             # one strip of 16 cells along g_B (copies [2, 3] or more would place a cell twice)
      fit: [2, 3]
      axis: smooth
      close: [1, -2]              # g_A^p* g_B^q* = I
      vary: [fold, bending]       # the two quantities adjusted (also: length, axis, sectors.0..2)
