# A cone of four rings of eight cells (paper Sec. 7, cones; Algorithm 4 with a dilatation): each
# cell spans 0.85 x 2 pi/8 rad of the sheet, its flat crease a wave from x1(0.8) = (0.8, 0) to
# x1(1) = (1, 0).  Because the crease ends in the direction it starts, x1(1) = 1.25 x1(0.8), the
# loops of rulings at its two ends are similar, and the homothety by eta = 1.25 about the centre
# (folded: about a point of the axis) stacks the next ring on the last: the rings meet along loops
# of straight rulings, a ring of straight creases between rings of curved ones.  One sheet (every
# ring stores the cell's energy); branch: unfolded folds it gently, folded deeply.
material: {modulus: 1.0, thickness: 0.01}
parameters: {amp: 0.02}
structure:
  group: rotation
  order: 8
  copies: [8, 4]
  copy_thickness: uniform
  cell:
    s: [0.8, 1]
    crease: {x: "s", y: "amp*sin(5*pi*(s - 0.8))"}
    rulings: [-1.420796, 1.420796]
    sheet_angle: 0.66758844
    branch: unfolded
