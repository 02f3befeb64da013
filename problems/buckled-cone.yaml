# A thin conical shell folded in rings (paper Sec. 7, cones; Algorithm 5 with a circle group): a
# conformal cell whose crease is one eighth of a wavy circle in the plane z = 0, tile 1 the cone
# from the apex over it cut by the parallel plane at r0 = 0.8 (the crease y0), tile 2 its mirror
# image.  Eight rotations about the axis (through the apex, along the crease plane's normal)
# close the ring; the dilatation eta = 1.3 about a point on the axis stacks 4 rings, each larger
# than the last.  The flat sheet is an annular sector that rolls up into a cone; curvefold energy
# reports that cone's radii and half angle, the shortening Delta L / L and the exact energy.
material: {modulus: 1.0, thickness: 0.01}
structure:
  group: conformal
  copies: [4, 8]
  eta: 1.3
  copy_thickness: uniform
  cell:
    s: [0, 1]
    plane: {origin: [0, 0, 0], axes: [[1, 0, 0], [0, 1, 0]]}
    crease: {x: "(1 + 0.02*sin(8*pi*s))*cos(pi*s/4)", y: "(1 + 0.02*sin(8*pi*s))*sin(pi*s/4)"}
    apex: [0, 0, 0.6]
    cut: {normal: [0, 0, 1], at: 0.8}
