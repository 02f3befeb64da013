# A cone folded from a sector of the sheet with circle groups on both states (paper Sec. 7, cones,
# built as the paper builds them with Algorithm 4): eight cells of 0.85 x 2 pi/8 rad each on the
# sheet (a sector of 0.85 of a turn) close into a ring that turns by 2 pi/8 per cell.  The flat
# crease is a wavy line from a small hole at the centre to the rim; the tiles' rulings leave it at
# -/+1.420796 rad.  branch: unfolded is the root of the folding condition continuous with the
# smooth cone (gentle folds); branch: folded pleats the cone deeply.  curvefold energy reports the
# smooth cone the sector rolls into (its half angle asin(0.85)) and the folded cone's height.
material: {modulus: 1.0, thickness: 0.01}
parameters: {amp: 0.02}
structure:
  group: rotation
  order: 8
  copies: 8
  cell:
    s: [0.2, 1]
    crease: {x: "s", y: "amp*sin(4*pi*s)"}
    rulings: [-1.420796, 1.420796]
    sheet_angle: 0.66758844
    branch: unfolded
