# An open fan of five cells folding (paper Sec. 4.4, Algorithm 4, and Sec. 6.2, folding motions):
# each cell spans 0.7 rad of the sheet; folded, the angle alpha between the two tiles' rulings
# (beta = 0.5 on the sheet) sets how far each cell turns about the axis, tan(theta2/2) =
# sin(alpha)/(K - cos(alpha)), K = sin(theta1/2 + beta)/sin(theta1/2).  alpha = beta is the flat
# fan; as alpha grows the fan folds, its turn rises to a largest value (where the two roots of a
# given turn meet) and falls again: one state per alpha along the whole motion.
#   curvefold path problems/rotation-fan.yaml --key structure.alpha=0.55:1.8 --out out/fan
material: {modulus: 1.0, thickness: 0.01}
parameters: {amp: 0.05}
structure:
  group: rotation
  alpha: 1.2
  copies: 5
  cell:
    s: [0.2, 1]
    crease: {x: "s", y: "amp*sin(4*pi*s)"}
    rulings: [-1.320796, 1.320796]
    sheet_angle: 0.7
