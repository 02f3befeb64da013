// shape.fold files read by the `fold` npm package (the FOLD format's reference library, which
// origami tools build on): its crease-pattern conversions must work on the root frame, its
// geometry must find every face counterclockwise, its filters must find the mountain and valley
// edges, and its ORIPA converter must write the crease pattern.  Usage: node check_fold.js FILE...
// (the package from NODE_PATH; `make setup` installs it).  Exit 1 on any failure.
const fs = require('fs');
const FOLD = require('fold');
let failures = 0;
for (const file of process.argv.slice(2)) {
  const fold = JSON.parse(fs.readFileSync(file, 'utf8'));
  const fail = (msg) => { console.log('FAIL: ' + file + ': ' + msg); failures++; };
  // the root frame: the crease pattern
  if (!(fold.frame_classes || []).includes('creasePattern')) fail('the root frame is not a crease pattern');
  if (fold.vertices_coords.some((v) => v.length !== 2)) fail('the root frame is not 2-D');
  let cw = 0;
  for (const f of fold.faces_vertices) {
    if (FOLD.geom.polygonOrientation(f.map((i) => fold.vertices_coords[i])) <= 0) cw++;
  }
  if (cw) fail(cw + ' faces not counterclockwise (FOLD.geom.polygonOrientation)');
  // the library's own view of the edges
  const m = FOLD.filter.mountainEdges(fold).length, v = FOLD.filter.valleyEdges(fold).length;
  const fa = fold.edges_foldAngle || [];
  const mm = fold.edges_assignment.filter((a) => a === 'M').length, vv = fold.edges_assignment.filter((a) => a === 'V').length;
  if (m !== mm || v !== vv) fail('the filters find ' + m + ' M and ' + v + ' V edges');
  if (FOLD.filter.mountainEdges(fold).some((e) => !(fa[e] < 0)) || FOLD.filter.valleyEdges(fold).some((e) => !(fa[e] > 0)))
    fail('a mountain fold angle is not negative or a valley one not positive');
  // the boundary: the library's edges from the faces agree with the file's B edges (an edge of
  // one face only) and its edge count with the file's (the helical cell once had 3 boundary edges
  // marked F: the edges of triangles without area were counted)
  const fromFaces = FOLD.convert.faces_vertices_to_edges({vertices_coords: fold.vertices_coords, faces_vertices: FOLD.convert.deepCopy(fold.faces_vertices)});
  const key = (e) => (e[0] < e[1] ? e[0] + ',' + e[1] : e[1] + ',' + e[0]);
  const libB = new Set(fromFaces.edges_vertices.filter((e, i) => fromFaces.edges_assignment[i] === 'B').map(key));
  const fileB = new Set(fold.edges_vertices.filter((e, i) => fold.edges_assignment[i] === 'B').map(key));
  const diff = [...libB].filter((k) => !fileB.has(k)).length + [...fileB].filter((k) => !libB.has(k)).length;
  if (diff) fail(diff + ' edges the library finds on the boundary (one face) and the file does not, or the reverse');
  if (fromFaces.edges_vertices.length !== fold.edges_vertices.length)
    fail('the faces have ' + fromFaces.edges_vertices.length + ' edges, the file ' + fold.edges_vertices.length);
  // neighbours sorted around each vertex on the crease pattern (the planar-graph conversions)
  const copy = FOLD.convert.deepCopy(fold);
  delete copy.file_frames;
  FOLD.convert.edges_vertices_to_vertices_vertices_sorted(copy);
  if (!copy.vertices_vertices || copy.vertices_vertices.length !== fold.vertices_coords.length)
    fail('no vertices_vertices from the crease pattern');
  // ORIPA: one line per edge of the crease pattern
  const opx = FOLD.convert.convertFromTo(FOLD.convert.deepCopy(copy), 'fold', 'opx');
  const lines = (opx.match(/<object class="oripa.OriLineProxy">/g) || []).length;
  if (lines !== fold.edges_vertices.length) fail('ORIPA export has ' + lines + ' lines, the crease pattern ' + fold.edges_vertices.length + ' edges');
  // the folded form: a 3-D child frame
  const fr = (fold.file_frames || [])[0];
  if (!fr || !(fr.frame_classes || []).includes('foldedForm') || fr.frame_parent !== 0 || !fr.frame_inherit ||
      fr.vertices_coords.length !== fold.vertices_coords.length || fr.vertices_coords.some((x) => x.length !== 3))
    fail('frame 1 is not the folded form (3-D, parent 0, inheriting)');
  if (!failures) console.log(file + ': ' + fold.faces_vertices.length + ' faces, ' + m + ' M, ' + v + ' V, ORIPA ' + lines + ' lines');
}
process.exit(failures ? 1 : 0);
