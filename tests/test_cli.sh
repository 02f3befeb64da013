#!/bin/bash
# The curvefold CLI end to end: outputs, every failure with its exit code and message, and
# that a failing command leaves earlier outputs untouched.
# usage: test_cli.sh CURVEFOLD PROBLEMS_DIR
set -u
CF=$1
PROBLEMS=$2
RUN=""
if [ -n "${CF_VALGRIND:-}" ]; then
  # make check-valgrind: every CLI run under valgrind; an error or leak changes the exit code
  RUN="valgrind -q --error-exitcode=99 --leak-check=full --show-possibly-lost=no --errors-for-leak-kinds=definite,indirect --suppressions=$(dirname "$0")/valgrind.supp"
fi
# under valgrind the heavy commands (path, design, scan: thousands of energies each, minutes under
# valgrind) run natively: the ASan stage (make check-sanitize) runs every one of them instrumented,
# so the valgrind stage stays a fast subset (energy, shape, check and the messages)
RUNH=""
PY=/usr/bin/python3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0
fail=0

# expect CODE PATTERN DESCRIPTION -- ARGS...: exit code and a message (stdout+stderr) matching PATTERN
expect() {
  local code=$1 pat=$2 what=$3
  shift 4
  local out rc
  local run=$RUN
  case "$1" in path | design | scan) run=$RUNH ;; esac
  out=$($run "$CF" "$@" 2>&1)
  rc=$?
  if [ "$rc" -eq "$code" ] && printf '%s' "$out" | grep -qE -- "$pat"; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    printf 'FAIL: %s (exit %s, want %s; output: %s)\n' "$what" "$rc" "$code" "$out"
  fi
}
ok() { if eval "$1"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $2"; fi; }

A=$PROBLEMS/annulus.yaml
expect 0 'total: 0\.215712018451450' "energy of the annulus prints the closed-form total" -- energy "$A"
expect 0 '"feasible":true' "energy --json prints one object" -- energy "$A" --json
out=$($RUN "$CF" energy "$A" --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys; d=json.load(sys.stdin); assert [t[\"side\"] for t in d[\"tiles\"]]==[\"left\",\"right\"]; assert d[\"tiles\"][0][\"surface\"]==1; assert abs(d[\"total\"]-0.2157120184514502)<1e-14; assert d[\"tiles\"][0][\"abserr\"]>=0'" \
  "the JSON has tiles with side, surface, energy, abserr, and the total"
expect 0 'total: ' "--set overrides a value" -- energy "$A" --set crease.folded.tau=0.5 --set tiles.left.boundary.circle.radius=0.6
expect 0 't = 0.5' "--t sets the folding time" -- energy "$A" --t 0.5
for f in "$PROBLEMS"/*.yaml; do expect 0 'valid problem' "check accepts $(basename "$f")" -- check "$f"; done
expect 0 'usage: curvefold energy' "energy --help" -- energy --help
expect 0 'usage: curvefold shape' "shape --help" -- shape --help
expect 0 'usage: curvefold check' "check --help" -- check --help
expect 0 'commands:' "--help" -- --help
expect 0 'doubly periodic sheet rolled up by a helical group: vertex.loops.cell' "--help names the loop cell" -- --help

# shapes: four files, each well formed
expect 0 'wrote .*shape.fold' "shape writes its files" -- shape "$A" --set crease.folded.tau=0.4 --out "$T/shape" --ns 16 --nv 4
ok "[ -s $T/shape/flat.vtp ] && [ -s $T/shape/folded.vtp ] && [ -s $T/shape/folded.obj ] && [ -s $T/shape/shape.fold ]" "all four shape files exist"
ok "$PY -c 'import xml.etree.ElementTree as E; r=E.parse(\"$T/shape/folded.vtp\").getroot(); p=r.find(\"PolyData/Piece\"); assert p.get(\"NumberOfPoints\")==\"$(( 17 * 9 + 17 ))\"; names=[a.get(\"Name\") for a in p.iter(\"DataArray\")]; assert {\"reference\",\"normal\",\"curvature\",\"energy_density\",\"point_tile\"} <= set(names)'" \
  "folded.vtp is VTK PolyData with reference, normal, curvature, energy density and point_tile (17 x 9 points and the right tile's 17 crease copies)"
ok "$PY -c 'import json; d=json.load(open(\"$T/shape/shape.fold\")); a=d[\"edges_assignment\"]; assert a.count(\"V\")+a.count(\"M\")==16; assert \"B\" in a; assert len(d[\"vertices_coords\"][0])==2; assert len(d[\"file_frames\"][0][\"vertices_coords\"][0])==3; assert \"creasePattern\" in d[\"frame_classes\"]; assert max(max(f) for f in d[\"faces_vertices\"]) < len(d[\"vertices_coords\"])'" \
  "shape.fold has the crease as M/V edges, the 2-D crease pattern as its root and the 3-D folded form as frame 1"
ok "[ \$(grep -c '^v ' $T/shape/folded.obj) -eq $(( 17 * 9 )) ] && [ \$(grep -c '^f ' $T/shape/folded.obj) -eq $(( 2 * 2 * 16 * 4 )) ]" "folded.obj has every vertex and triangle"
ok "[ \"\$(head -c 4 $T/shape/shape.png | od -An -c | tr -d ' ')\" = '211PNG' ]" "shape.png is a PNG picture"
ok "[ -z \"\$(ls $T/shape | grep tmp)\" ]" "no temporary files are left"
sum1=$(cat "$T"/shape/* | md5sum)
expect 3 'flat state' "a failing shape reports the failure" -- shape "$A" --t 0 --out "$T/shape"
ok "[ \"\$(cat $T/shape/* | md5sum)\" = \"$sum1\" ]" "a failing shape leaves the earlier outputs untouched"

# states that are not isometric folds: exit 3, with the cause and where
expect 3 '\|kappa0\| >= \|kappa\|.*left tile at s=' "kappa < kappa0 cannot fold" -- energy "$A" --set crease.folded.kappa=0.5
expect 3 'rulings cross inside the tile.*left tile at s=' "rulings crossing is reported with its tile and s" -- energy "$A" --set crease.folded.kappa=1.2 --set crease.folded.tau=1
expect 3 'flat state' "the flat state is reported" -- energy "$A" --t 0
expect 3 'does not reach the tile boundary.*right tile at s=' "a ruling that misses its boundary is reported" -- energy "$A" --set tiles.right.boundary.circle.radius=0.8
expect 3 'kappa = 0.*s=0.5' "an inflection without matching zeros is reported" -- energy "$A" --set 'crease.folded.kappa=s - 0.5' --set crease.s=[0.5,1] --set crease.reference.kappa0=0.1

# straight crease segments (kappa = kappa0 = 0 on an interval): planar tiles with no energy
ST="$PROBLEMS/straight.yaml"
expect 0 'straight segment: s in \[-1, 0\], planar tiles, energy 0' "energy reports a straight segment" -- energy "$ST"
expect 0 '"straight":\[\[-1,0\]\]\}$' "energy --json reports the segment as [s_a, s_b]" -- energy --json "$ST"
ok "[ \"\$($CF energy --json "$PROBLEMS/annulus.yaml" | grep -c straight)\" = 0 ]" "a crease without straight segments has no straight key"
expect 2 'straight segment at t=1 \(s in \[-1, 0\], planar tiles\).*expected --model tile or profile' "design refuses the sheet model on a crease with a straight segment (its planar tiles' thickness would go unchecked)" -- design "$ST" --model sheet:3 --goal stiffness --target energy:left@1=0.03 --out "$T/bad"
Q='max(abs(s) - 0.25, 0)'
expect 3 'straight crease segment .*cannot be closed.*left tile at s=-0.25' "a segment whose planes differ on its two sides exits 3 naming s" -- energy "$ST" \
  --set "crease.reference.kappa0=if(s < 0, 0.6, 0.4)*$Q^3" --set "crease.folded.kappa=1.2*$Q^3" --set "crease.folded.tau=0.3*$Q^3"
expect 3 'straight crease segment .*at s=-1' "a crease straight throughout exits 3" -- energy "$ST" --set crease.reference.kappa0=0 --set crease.folded.kappa=0
expect 0 'wrote .*shape.fold' "shape writes a crease with a straight segment" -- shape "$ST" --out "$T/straight" --ns 16 --nv 4
ok "[ -s $T/straight/flat.vtp ] && [ -s $T/straight/folded.vtp ] && [ -s $T/straight/folded.obj ] && [ -s $T/straight/shape.fold ] && [ -s $T/straight/pattern.svg ]" \
  "the straight segment's shape files exist"
ok "$PY -c 'import json; d=json.load(open(\"$T/straight/shape.fold\")); a=d[\"edges_assignment\"]; f=d[\"edges_foldAngle\"]; c=[f[i] for i in range(len(a)) if a[i] in \"MV\"]; assert len(c)==16 and all(x != 0 for x in c) and len(set(c[:8]))==1 and abs(abs(c[0])-120)<1e-6'" \
  "shape.fold folds the whole crease; on the straight segment (its first 8 edges) at one angle, 120 degrees (n1.n2 = -1/2)"

# two sheets joined at one crease (tiles.right.reference): each tile's closed form, the four
# branches, a crease pattern per sheet, keys of the right sheet, the path's start
TS="$PROBLEMS/two-sheets.yaml"
expect 0 'left  tile \(surface 1\): energy 0\.149718801748149' "energy of two sheets: the left tile's closed form (docs/THEORY.md section 4)" -- energy "$TS"
expect 0 'right tile \(surface 2\): energy 0\.149340566158086' "energy of two sheets: the right tile's closed form on its own sheet" -- energy "$TS"
expect 0 'right tile \(surface 1\)' "branch AB puts the right tile on surface 1 of its own sheet" -- energy "$TS" --set branch=AB
expect 0 '"branch":"BA"' "energy --json names a mixed branch" -- energy --json "$TS" --set branch=BA
expect 0 'right tile from its own sheet: folding \(kappa0 given\), x0\(s1\) = \(1, 0\)' "check describes the right tile's own sheet" -- check "$TS"
expect 0 'wrote .*sheet-right.fold' "shape writes a crease pattern per sheet" -- shape "$TS" --out "$T/sheets" --ns 16 --nv 4
ok "[ -s $T/sheets/sheet-left.fold ] && [ -s $T/sheets/sheet-right.fold ] && [ -s $T/sheets/pattern-left.svg ] && [ -s $T/sheets/pattern-right.svg ] && [ ! -e $T/sheets/shape.fold ] && [ -s $T/sheets/folded.obj ]" \
  "two sheets: sheet-left/right.fold and pattern-left/right.svg, no single shape.fold, and the joined folded.obj"
ok "$PY -c 'import json; L=json.load(open(\"$T/sheets/sheet-left.fold\")); R=json.load(open(\"$T/sheets/sheet-right.fold\")); assert len(L[\"vertices_coords\"])==len(R[\"vertices_coords\"])==17*5; assert abs(min(v[0] for v in R[\"vertices_coords\"])-1.0) < 1e-12 and max(v[0] for v in L[\"vertices_coords\"]) <= 1+1e-12; assert set(L[\"edges_assignment\"]) <= {\"B\",\"F\"}'" \
  "each sheet's FOLD holds its tile only (17 x 5 points), on its own side of x = 1, its crease an edge to join (B)"
expect 0 'tiles.right.reference.kappa0' "scan runs over the right sheet's kappa0" -- scan "$TS" --axis tiles.right.reference.kappa0=-0.7:-0.3:3 --out "$T/sscan" --no-plots
ok "[ \"\$(grep -c ',ok,' $T/sscan/scan.csv)\" = 3 ]" "the scan over the right sheet folds at its 3 points"
expect 2 'have no common flat start.*expected --start-t' "path from the flat state is refused on two sheets (no state is flat on both)" -- path "$TS" --out "$T/spath"
expect 2 'fold angle .* defined for one sheet' "path --max-fold-angle is refused on two sheets" -- path "$TS" --start-t 0.5 --max-fold-angle 90 --out "$T/spath"
expect 0 'verified true' "path runs on two sheets from --start-t" -- path "$TS" --start-t 0.5 --out "$T/spath"
expect 2 'branch AB puts the tiles on one surface of one sheet' "branch AB on one sheet is refused" -- energy "$A" --set branch=AB
expect 2 'target branch AB needs two sheets' "design --target-branch AB on one sheet is refused" -- design "$A" --target-branch AB --out "$T/sdes"
expect 2 'target-branch is a crease design.s option; a structure has no branches' "design of a structure with --target-branch AB is refused (it crashed: no crease to ask)" -- design "$PROBLEMS/rotation.yaml" --goal stiffness --target energy@1=3e-6 --target-branch AB --out "$T/sdes2"
expect 2 'target-branch is a crease design.s option' "design of a structure refuses --target-branch B too (it was ignored)" -- design "$PROBLEMS/rotation.yaml" --goal stiffness --target energy@1=3e-6 --target-branch B --path 0:1:4 --out "$T/sdes3"
expect 2 'nodes is a crease design.s option; a vertex' "design of a vertex refuses --nodes (it was ignored)" -- design "$PROBLEMS/miura-vertex.yaml" --goal stiffness --target energy@1=1e-8 --nodes 8 --out "$T/sdes4"
expect 2 'target is read by --goal stiffness, and this design.s goal is branch' "a branch design refuses --target (a forgotten --goal stiffness)" -- design "$PROBLEMS/two-branches.yaml" --target-branch B --target energy@1=5 --path 0:1:4 --out "$T/sdes5"
expect 2 'profile is read by --goal profile' "a branch design refuses --profile" -- design "$PROBLEMS/two-branches.yaml" --profile t --path 0:1:4 --out "$T/sdes6"
# two-branches.yaml with the right tile on its own sheet (kappa0 0.8): per tile letter the energies
# E_left(A) 0.194 < E_left(B) 0.237, E_right(B) 0.110 < E_right(A) 0.120, so AB is the cheapest of
# the four; every other branch competes with the target, not only the one with both letters changed
sed 's/  right: {boundary:/  right: {reference: {kappa0: 0.8}, boundary:/' "$PROBLEMS/two-branches.yaml" > "$T/tb2.yaml"
expect 3 'target branch A is not cheaper than branch AB' "design on two sheets: target A fails against AB (one letter changed), though B costs more" -- design "$T/tb2.yaml" --target-branch A --out "$T/tb2-a"
expect 0 'margin E_other/E_target 1\.0157.* along 16 states of branch AB' "design on two sheets: target AB's margin is against its cheapest competitor" -- design "$T/tb2.yaml" --target-branch AB --out "$T/tb2-ab"
ok "$PY -c '
import csv
rows = list(csv.DictReader(open(\"$T/tb2-ab/design.csv\")))
ts = sorted({r[\"t\"] for r in rows if r[\"role\"] == \"competitor\"})
assert len(ts) == 16, ts
for t in ts:
    assert sorted(r[\"branch\"] for r in rows if r[\"t\"] == t and r[\"role\"] == \"competitor\") == [\"A\", \"B\", \"BA\"], t
m = {}
for key in (\"before\", \"after\"):
    tgt = {r[\"t\"]: float(r[\"E_total_\" + key]) for r in rows if r[\"role\"] == \"target\"}
    m[key] = min(float(r[\"E_total_\" + key]) / tgt[r[\"t\"]] for r in rows if r[\"role\"] == \"competitor\")
import json
d = json.load(open(\"$T/tb2-ab/design.json\"))
assert abs(m[\"before\"] - 1.0157) < 1e-4 and m[\"after\"] > m[\"before\"], m
'" "design.csv of a two-sheet branch design holds the three competitors at each of the 16 states, and the least ratio before is 1.0157"
sed 's/reference: {kappa0: -0.5}/reference: {gamma: 1.5707963267948966}/' "$TS" > "$T/ts-flat.yaml"
expect 3 'not an isometric fold: flat state.*found while planning the right tile.s own sheet' "a right sheet that cannot be planned is named (exit 3)" -- energy "$T/ts-flat.yaml"
ok "$RUN \"$CF\" energy --json \"$T/ts-flat.yaml\" 2>/dev/null | $PY -c 'import json,sys; e=json.load(sys.stdin)[\"error\"]; assert e[\"exit\"]==3 and \"the right tile\x27s own sheet\" in e[\"message\"], e'" \
  "energy --json names the sheet that cannot be planned in its error message"

# text after the first YAML value was never read: '"1 + t" + 3' ran with 1 + t, junk after "..." ran the file
expect 2 'malformed value .*did not find expected <document start>' "a --set value with text after its YAML value is refused" -- energy "$A" --set 'crease.folded.kappa="1 + t" + 3'
{ cat "$A"; printf -- '...\n]]] not yaml {{{\n'; } > "$T/junk.yaml"
expect 2 "junk.yaml:$(($(wc -l < "$A") + 2)):1: malformed YAML" "text after the document's end is refused, at its line" -- energy "$T/junk.yaml"
{ cat "$A"; printf '# comment \377\n'; } > "$T/nonutf8.yaml"
printf 'a: 1\rb: 2\r# \303\251\303\251 x\377\r' > "$T/cr.yaml"
expect 2 "cr.yaml:3:7: malformed YAML: invalid leading UTF-8 octet" "a bad byte's position counts a lone CR as a line break and a 2-byte character as one column" -- check "$T/cr.yaml"
expect 2 "nonutf8.yaml:$(($(wc -l < "$A") + 1)):11: malformed YAML: invalid leading UTF-8 octet" "a byte that is not UTF-8 is named at its line and column (it said 1:1)" -- energy "$T/nonutf8.yaml"
# an energy beyond doubles is refused (exit 2), never printed as inf or NaN (docs: never NaN or inf)
BIG="--set material.modulus=1e308 --set material.thickness=100"
expect 2 'energy is beyond doubles' "a crease's energy beyond doubles exits 2" -- energy "$A" $BIG
ok "$RUN \"$CF\" energy --json \"$TS\" $BIG 2>/dev/null | $PY -c 'import json,sys; e=json.load(sys.stdin)[\"error\"]; assert e[\"exit\"]==2 and e[\"code\"]==\"nonfinite\", e'" \
  "energy --json of an energy beyond doubles is a JSON error (no bare inf)"
expect 2 'the cell.s energy is not finite' "a structure's energy beyond doubles exits 2" -- energy "$PROBLEMS/rotation.yaml" $BIG
expect 2 'the vertex.s energy is not finite' "a vertex's energy beyond doubles exits 2" -- energy "$PROBLEMS/miura-vertex.yaml" $BIG
# keys of a crease on a structure or a vertex: refused (they set fields nothing reads)
expect 2 'crease.folded.kappa. is not a key of this problem \(a structure' "scan of a structure over a crease key is refused" -- scan "$PROBLEMS/rotation.yaml" --x crease.folded.kappa=1:2:3 --out "$T/sk1"
expect 2 'tiles.left.thickness. is not a key of this problem \(a vertex' "path of a vertex over a tiles key is refused" -- path "$PROBLEMS/miura-vertex.yaml" --key tiles.left.thickness=1:2 --grid 5 --frames 0 --out "$T/sk2"

# invalid input: exit 2, FILE:LINE:COL or the key path, what is wrong and what was expected
w() { printf '%s\n' "$2" > "$T/$1"; }
base='material: {modulus: 1.0, thickness: 1.0}
crease:
  s: [0, 1.5707963267948966]
  reference: {kappa0: 1, start: [1, 0], heading_deg: 90}
  folded: {kappa: "KAPPA", tau: "0"}
tiles:
  left:  {boundary: {circle: {center: [0, 0], radius: RADIUS}}}
  right: {boundary: {circle: {center: [0, 0], radius: 1.5}}}
branch: A'
mk() { local s=${base/KAPPA/$2}; s=${s/RADIUS/$3}; w "$1" "$s"; }
mk bad_expr.yaml '1 + * t' 0.5
expect 2 'bad_expr.yaml:5:[0-9]+: bad expression at "crease.folded.kappa".*expected' "a bad expression gives its line, column and key" -- energy "$T/bad_expr.yaml"
mk bad_var.yaml '1 + x' 0.5
expect 2 'bad_var.yaml:5:[0-9]+: .*unknown variable "x"' "an unknown variable in an expression is named" -- energy "$T/bad_var.yaml"
mk bad_type.yaml '2' '[1, 2]'
expect 2 'bad_type.yaml:7:[0-9]+: wrong type at "tiles.left.boundary.circle.radius".*expected a number' "a wrong type gives its line and key" -- energy "$T/bad_type.yaml"
mk bad_range.yaml '2' '-1'
expect 2 'bad_range.yaml:7:[0-9]+: .*radius = -1 is out of range; expected > 0' "an out-of-range value is reported" -- energy "$T/bad_range.yaml"
mk bad_nan.yaml '2' '.nan'
expect 2 'bad_nan.yaml:7:[0-9]+: .*not finite' "NaN in the input is rejected" -- energy "$T/bad_nan.yaml"
mk bad_nonfinite.yaml 'sqrt(-1 - s)' 0.5
expect 2 'not finite .*s=' "an expression that evaluates to NaN is reported with s" -- energy "$T/bad_nonfinite.yaml"
printf '%s\n' 'crease: {s: "a\0b"}' > "$T/nul.yaml" # the YAML escape \0: a NUL inside a value
expect 2 'NUL byte in a value' "a NUL byte in a value is reported (a use-after-free found by the fuzzer)" -- energy "$T/nul.yaml"
w bad_yaml.yaml 'crease: [1, 2
tiles: {'
expect 2 'bad_yaml.yaml:[0-9]+:[0-9]+: malformed YAML' "malformed YAML gives a position" -- energy "$T/bad_yaml.yaml"
mk bad_key.yaml '2' '0.5'
printf 'colour: red\n' >> "$T/bad_key.yaml"
expect 2 'bad_key.yaml:10:[0-9]+: unknown key "colour"' "an unknown key is reported with its line" -- energy "$T/bad_key.yaml"
mk missing.yaml '2' '0.5'
grep -v '^branch' "$T/missing.yaml" | grep -v right > "$T/missing2.yaml"
expect 2 'missing key "right" in "tiles"' "a missing key is named" -- energy "$T/missing2.yaml"
expect 2 '^--set: unknown key "kapa" in "crease.folded"' "an override of an unknown key is rejected" -- energy "$A" --set crease.folded.kapa=2
expect 2 'branch "C"; expected A or B' "a bad branch is rejected" -- energy "$A" --set branch=C
expect 2 'arc-length interval.*expected s1 < s2' "a reversed interval in the file is rejected" -- energy "$A" --set 'crease.s=[1, 0]'
expect 2 'the thickness is <= 0 there' "a thickness profile that reaches 0 is rejected" -- energy "$A" --set 'tiles.left.thickness=0.5 - s'
expect 2 'cannot open' "a missing file is reported" -- energy "$T/nonexistent.yaml"
expect 2 'unknown command' "an unknown command is rejected" -- fold "$A"
expect 2 'unknown option "--bogus"' "an unknown option is rejected" -- energy "$A" --bogus
expect 2 '--t needs a finite number' "a non-numeric --t is rejected" -- energy "$A" --t nan
expect 2 'shape needs --out' "shape without --out is rejected" -- shape "$A"

# folding paths
expect 0 'verified true' "path optimises and verifies the annulus path" -- path "$A" --set crease.folded.tau=0.8 --objective integral --images 8 --frames 5 --out "$T/path"
ok "[ -s $T/path/path.csv ] && [ -s $T/path/energy.png ] && [ -s $T/path/landscape.png ] && [ \$(grep -c DataSet $T/path/motion.pvd) -eq 5 ] && [ \$(ls $T/path/frames | grep -c vtp) -eq 5 ] && [ \$(ls $T/path/frames | grep -c obj) -eq 5 ]" \
  "path writes path.csv, energy.png, landscape.png and a 5-frame VTK series with OBJ frames"
ok "$PY -c 'import json; d=json.load(open(\"$T/path/path.json\")); assert d[\"verified\"] is True and d[\"objective\"]==\"integral\" and d[\"algorithm\"]==\"LD_SLSQP\" and d[\"evaluations\"][\"nlopt\"]>0'" \
  "path.json records the objective, algorithm, evaluations and the verification"
expect 0 'fixed path: peak energy' "path --fixed evaluates the file's motion" -- path "$A" --fixed --set 'crease.folded.tau=7*t^2*(t-1)^2' --frames 0 --out "$T/fixed"
expect 2 'max-fold-angle shapes a searched path and is not read there' "path --fixed refuses an option only a searched path reads, never ignores it" -- path "$A" --fixed --max-fold-angle 30 --out "$T/fixed-opt"
ok "[ ! -e $T/fixed-opt ]" "the refused --fixed path writes no folder"
expect 2 't0 is the start of --fixed' "path refuses --t0 without --fixed (a searched path starts at --start-t)" -- path "$A" --t0 0.2 --out "$T/t0-only"
# every path mode refuses what it does not read (each was ignored, the result as without it)
expect 2 'algorithm NOT_AN_ALGO: the quasi-static steps minimise under an equality' "path --quasistatic refuses an unknown --algorithm (it ran LD_SLSQP)" -- path "$A" --quasistatic 4 --algorithm NOT_AN_ALGO --frames 0 --out "$T/qs-bad"
expect 2 'algorithm LD_MMA: .*which it does not take' "path --quasistatic refuses an algorithm without equality constraints" -- path "$A" --quasistatic 4 --algorithm LD_MMA --frames 0 --out "$T/qs-mma"
expect 2 'objective shapes an optimised path and is not read by --quasistatic' "path --quasistatic refuses --objective" -- path "$A" --quasistatic 4 --objective integral --frames 0 --out "$T/qs-obj"
expect 2 'progress is the coordinate of --quasistatic' "path refuses --progress without --quasistatic" -- path "$A" --progress fold-angle:0.5 --images 4 --frames 0 --out "$T/pg"
expect 2 'grid is an option of a path over keys' "a crease's path refuses --grid (a path over keys' option)" -- path "$A" --images 4 --grid 7 --frames 0 --out "$T/pgrid"
expect 2 'fixed is an option of a crease.s path and is not read by a path over keys \(a structure\)' "a structure's path refuses --fixed" -- path "$PROBLEMS/rotation.yaml" --key t=0.5:1 --grid 5 --frames 0 --fixed --out "$T/kfix"
expect 2 'max-fold-angle is an option of a crease.s path' "a vertex's path refuses --max-fold-angle" -- path "$PROBLEMS/miura-vertex.yaml" --key vertex.sheet.width=1.2:1.3 --grid 5 --frames 0 --max-fold-angle 10 --out "$T/kmfa"
expect 3 'the start state violates the kappa margin' "path checks --margin-kappa at its ends (it failed later with a wrong reason)" -- path "$A" --images 4 --frames 0 --margin-kappa 0.6 --start-t 0.9 --out "$T/pmk"
expect 2 'margin-kappa 0.3: the flat start has' "path refuses --margin-kappa > 0 from the flat start (its margin is 0)" -- path "$A" --images 4 --frames 0 --margin-kappa 0.3 --out "$T/pmk2"
MANY=$(for i in $(seq 70); do printf -- '--set material.modulus=1 '; done)
expect 2 'max-fold-angle is an option of a crease.s path' "a path over keys refuses a crease option after 70 overrides (the refusals once stopped at 64 options)" -- path "$PROBLEMS/rotation.yaml" --key t=0.5:1 --grid 5 --frames 0 $MANY --max-fold-angle 10 --out "$T/kmany"
expect 2 'recheck shapes an optimised path and is not read by --quasistatic' "path --quasistatic refuses --recheck" -- path "$A" --quasistatic 4 --recheck 8 --frames 0 --out "$T/qsrc"
expect 2 'goal-tol is the stiffness goal.s tolerance' "a branch design refuses --goal-tol" -- design "$PROBLEMS/two-branches.yaml" --goal-tol 1e-3 --out "$T/dgt"
expect 0 'barrier path' "path --recheck 2 sets the crease path's dense re-check (2 samples per segment)" -- path "$A" --images 4 --recheck 2 --frames 0 --out "$T/prc"
ok "[ \"\$(wc -l < $T/prc/path.csv)\" = 12 ]" "the path re-checked at 2 samples on each of its 5 segments: 11 rows and the header"
ok "$PY -c '
import csv, math
rows = list(csv.DictReader(open(\"$T/fixed/path.csv\")))
worst = 0
for r in rows[1:]:
    t = float(r[\"t\"]); k = 1 + t; tau = 7*t*t*(t-1)**2; K = k*k + tau*tau - 1
    E = math.pi/48*K/2*math.log((2.25*K - tau*tau)/(0.25*K - tau*tau))
    worst = max(worst, abs(float(r[\"E_total\"]) - E)/E)
assert worst < 1e-11, worst
'" "the fixed motion 2 in path.csv matches the closed form at every t (1e-11)"
expect 3 'end state.*rulings cross' "an infeasible end state exits 3" -- path "$A" --set crease.folded.kappa=1.2 --set crease.folded.tau=1 --out "$T/bad"
expect 2 'unknown NLopt algorithm "LD_NOPE"' "an unknown algorithm exits 2" -- path "$A" --algorithm LD_NOPE --out "$T/bad"
expect 3 'end state folds to 120 degrees .* beyond the bound 100' "an end state beyond --max-fold-angle exits 3" -- path "$A" --max-fold-angle 100 --out "$T/bad"
expect 2 '--max-fold-angle needs degrees' "a fold-angle bound outside (0, 180] exits 2" -- path "$A" --max-fold-angle 200 --out "$T/bad"
expect 2 '--objective is barrier or integral' "an unknown objective exits 2" -- path "$A" --objective fastest --out "$T/bad"
ok "[ ! -e $T/bad ]" "failed paths write nothing"

# design
W=$PROBLEMS/two-branches.yaml
expect 2 'is 1e\+70 long; expected at most 10000' "a crease longer than the reference table allows is refused (the fuzzer found its overflow)" -- energy "$PROBLEMS/wavy.yaml" --set 'crease.s=[0, 1e70]'
expect 0 'scanned 2 points \(1 feasible\)' "a scan axis running the crease beyond that length marks the state invalid, no overflow" -- scan "$PROBLEMS/wavy.yaml" --x crease.s.1=1:1e70:2 --out "$T/longs" --quiet
expect 0 'margin E_other/E_target 0\.89.* -> 1\.0' "design prefers branch B along the path and reports the margin" -- design "$W" --target-branch B --path 0:1:8 --out "$T/des"
ok "[ -s $T/des/design.json ] && [ -s $T/des/design.csv ] && [ -s $T/des/overrides.txt ] && [ -s $T/des/thickness.png ] && [ -s $T/des/energy.png ] && [ -s $T/des/thickness.vtp ]" \
  "design writes design.json, design.csv, overrides.txt, thickness.png, energy.png, thickness.vtp"
ok "$PY -c 'import json; d=json.load(open(\"$T/des/design.json\")); assert d[\"verified\"] is True and d[\"goal_after\"] > 1 > d[\"goal_before\"]; assert abs(d[\"volume_after\"]/d[\"volume_before\"]-1) < 1e-8'" \
  "design.json: verified, margin above 1 (below before), the volume kept"
eb=$($RUN "$CF" energy "$W" --set branch=B --set-file "$T/des/overrides.txt" --json)
ea=$($RUN "$CF" energy "$W" --set branch=A --set-file "$T/des/overrides.txt" --json)
ok "$PY -c 'import json,csv; b=json.loads(\"\"\"$eb\"\"\"); a=json.loads(\"\"\"$ea\"\"\"); r=[x for x in csv.DictReader(open(\"$T/des/design.csv\")) if x[\"role\"]==\"target\" and float(x[\"t\"])==1.0][0]; assert abs(b[\"total\"]-float(r[\"E_total_after\"])) <= 1e-15*b[\"total\"]; assert a[\"total\"] > b[\"total\"]'" \
  "energy --set-file overrides.txt reproduces the designed energy bit for bit, and branch B is the cheaper"
expect 0 'thickness in \[0\.2, ' "a Bernstein profile design keeps its bounds" -- design "$W" --target-branch B --model profile:6 --path 0:1:6 --out "$T/des2"
# a target 2e4 times below the file's energy: the start is scaled along the file's thickness first (E
# is linear in h^3), so the design reaches the bound h_min = 0.2 (E = 0.2157 x 0.008); SLSQP stopped at
# the start after one evaluation and the report called the start the best
expect 3 'not reached within 1e-06: the best is 0\.00172569' "a stiffness target below reach: the design goes to the thickness bound and names the best there" -- design "$A" --goal stiffness --target energy@1=1e-5 --path 0:1:4 --out "$T/des-far"
expect 0 'rms misfit to E\*\(t\) 185\.5.* -> 0\.4921' "a structure's profile design 1000 times below reach goes to the bound (it stayed at the start)" -- design "$PROBLEMS/conformal.yaml" --goal profile --profile 1e-7 --path 0:1:4 --out "$T/des-far2"
# a crease with a straight segment: each tile's area differs between the two quadrature rules by
# 7e-7 of 0.5 (in opposite senses), so the fixed budget holds to that, not to 1e-8 (it failed every time)
expect 0 'verified true' "the default design of problems/straight.yaml passes its re-check (the budget within the rules' disagreement)" -- design "$PROBLEMS/straight.yaml" --target-branch B --out "$T/des-st"
# design mode (gamma given): the flat sheet follows kappa at each state, so h(x, y) must hold its bounds on
# every state's tile, not only the design state's (a cubic went below 0 at t = 0.3 and failed the re-check)
sed 's/reference: {kappa0: 1, start/reference: {gamma: 0.5, start/' "$W" > "$T/tbg.yaml"
expect 0 'verified true' "a sheet-model design on a sheet in design mode keeps h(x, y) within its bounds at every state" -- design "$T/tbg.yaml" --model sheet:3 --target-branch B --path 0.2:1:8 --out "$T/des-g"
ok "$PY -c 'import json; d=json.load(open(\"$T/des-g/design.json\")); assert d[\"verified\"] is True; lo=min(t[\"h_min\"] for t in d[\"tiles\"]); assert lo >= 0.2-1e-9, lo'" \
  "the design-mode sheet design's design.json is verified, its least thickness over every state at least h_min 0.2"
expect 0 'total: ' "the engine folds the designed design-mode sheet at t = 0.3 (h > 0 there)" -- energy "$T/tbg.yaml" --set-file "$T/des-g/overrides.txt" --t 0.3
expect 0 'worst target miss [0-9.e-]+' "a stiffness design with an energy target per tile" -- design "$A" --goal stiffness --target energy:left@1=0.5 --target energy:right@1=0.1 --out "$T/des3"
expect 2 'below h_min x area' "a budget too small for h_min exits 2" -- design "$A" --goal stiffness --target energy@1=0.3 --volume 0.1 --out "$T/bad"
expect 3 'target 1 .* is not reached' "an energy no thickness reaches exits 3" -- design "$A" --goal stiffness --target energy@1=1e6 --out "$T/des4"
expect 3 'not cheaper than branch B' "a branch that no thickness can favour exits 3" -- design "$A" --path 0:1:4 --out "$T/des5"
expect 2 '--model is tile, profile\[:N\] or sheet\[:P\]' "an unknown model exits 2" -- design "$A" --model foo --out "$T/bad"
expect 2 '--target needs KIND' "a malformed target exits 2" -- design "$A" --goal stiffness --target energy1=2 --out "$T/bad"
expect 2 'is unknown or cannot take' "an unknown algorithm exits 2" -- design "$W" --algorithm LD_NOPE --out "$T/bad"
printf 'tiles.left.thickness\n' > "$T/bad.set"
expect 2 'bad.set:1: .* is not KEY.PATH=VALUE' "a malformed --set-file line names the file and line" -- energy "$A" --set-file "$T/bad.set"
expect 2 'bernstein coefficient 1 = -1; expected > 0' "a Bernstein coefficient <= 0 is refused" -- energy "$A" --set 'tiles.left.thickness={bernstein: [1, -1]}'
expect 2 'the thickness is <= 0 there .*sheet field' "a sheet thickness <= 0 somewhere is refused with the s of the ruling" -- energy "$A" --set 'tiles.left.thickness={sheet: "x - 0.5"}'
ok "[ ! -e $T/bad ]" "failed designs write nothing"
expect 0 'thickness: left profile h\(s\), Bernstein; right sheet h\(x, y\), numerical' "energy names each tile's thickness model" -- energy "$A" --set 'tiles.left.thickness={bernstein: [1, 2]}' --set 'tiles.right.thickness={sheet: "1 + 0.1*x"}'
expect 0 '"thickness":"constant"' "energy --json names the thickness model" -- energy "$A" --json
# --json failures: one JSON object on stdout (stderr keeps the sentence), with the exit code and where
export JOUT
JOUT=$($RUN "$CF" energy "$A" --set crease.folded.tau=-5 --json 2>/dev/null); jrc=$?
ok "[ $jrc -eq 3 ] && $PY -c 'import json,os; d=json.loads(os.environ[\"JOUT\"]); e=d[\"error\"]; assert d[\"schema_version\"]==1 and e[\"exit\"]==3 and e[\"code\"]==\"cross\" and e[\"side\"]==\"left\" and 0<e[\"s\"]<2'" "energy --json of a state that is no fold prints the error as JSON (exit 3, the tile and the s)"
printf 'crease: [1,\n' > "$T/badj.yaml"
JOUT=$($RUN "$CF" check "$T/badj.yaml" --json 2>/dev/null); jrc=$?
ok "[ $jrc -eq 2 ] && $PY -c 'import json,os; e=json.loads(os.environ[\"JOUT\"])[\"error\"]; assert e[\"exit\"]==2 and e[\"line\"]==2 and e[\"column\"]==1 and e[\"file\"].endswith(\"badj.yaml\")'" "check --json of malformed YAML prints the error as JSON with its line and column"
JOUT=$($RUN "$CF" check "$A" --json); jrc=$?
ok "[ $jrc -eq 0 ] && $PY -c 'import json,os; d=json.loads(os.environ[\"JOUT\"]); assert d[\"valid\"] and d[\"kind\"]==\"crease\" and len(d[\"tiles\"])==2'" "check --json prints the summary as one JSON object"
expect 0 'right tile: .*thickness sheet field h\(x, y\)' "check names a sheet thickness field" -- check "$A" --set 'tiles.right.thickness={sheet: "1 + x"}'
expect 0 'left tile: .*profile h\(s\) \(Bernstein\)' "check names a Bernstein profile" -- check "$A" --set-file "$T/des2/overrides.txt"

# structures (translation group)
S=$PROBLEMS/translation.yaml
expect 0 'translation group, 5 x 2 cells' "energy of a translation structure" -- energy "$S"
expect 0 'checks: shared creases [0-9.e-]+ \(folded\)' "energy reports the structure's compatibility checks" -- energy "$S"
out=$($RUN "$CF" energy "$S" --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys; d=json.load(sys.stdin); assert d[\"checks\"][\"crease_mismatch\"] < 1e-12 and d[\"checks\"][\"developability\"] < 1e-12 and d[\"checks\"][\"isometry\"] < 1e-8; assert abs(d[\"total\"] - 10*(d[\"cell\"][\"tile1\"]+d[\"cell\"][\"tile2\"])) <= 1e-15*d[\"total\"]'" \
  "the structure's JSON: shared creases, developability and isometry within tolerance, total = 10 cells"
expect 0 'wrote .*/shape.fold' "shape writes a translation structure" -- shape "$S" --out "$T/struct"
ok "[ -s $T/struct/flat.vtp ] && [ -s $T/struct/folded.vtp ] && [ -s $T/struct/folded.obj ] && [ -s $T/struct/shape.png ]" \
  "the structure's VTK, OBJ and picture are written"
ok "$PY -c 'import json; d=json.load(open(\"$T/struct/shape.fold\")); a=d[\"edges_assignment\"]; assert a.count(\"U\") == 0 and a.count(\"V\") == 640 and a.count(\"M\") == 512 and a.count(\"B\") > 0 and len(d[\"vertices_coords\"]) == len(d[\"file_frames\"][0][\"vertices_coords\"])'" \
  "the structure's FOLD file: every cell's crease a valley (10 x 64 edges), the creases between cells mountains (4 x 2 x 64), merged vertices"
expect 0 'translation structure: 5 x 2 cells' "check summarises a structure" -- check "$S"
expect 2 'unknown group "miura"; expected translation, circle, helical, conformal or rotation' "an unknown group is refused with the line" -- energy "$S" --set structure.group=miura
expect 2 'degenerates at s=' "a degenerate cell (n1.t2 = 0) is refused with its s" -- energy "$S" --set 'structure.cell.tile2.ruling=[0, 0, 1]'
expect 2 'expected whole numbers of copies' "fractional copies are refused" -- energy "$S" --set 'structure.copies=[2.5, 1]'
C=$PROBLEMS/buckled-cylinder.yaml
expect 0 'buckled cylinder: radius 0\.76394.*Delta L/L = 0\.0748.*mid-line estimate' "energy of a buckled cylinder reports the shortening and the mid-line estimate" -- energy "$C"
expect 0 'closure g\^8 = I to' "the circle structure's closure is checked" -- energy "$C"
expect 2 '9 copies around a circle group of order 8: the cells would overlap' "overlapping cells are refused" -- energy "$C" --set 'structure.copies=[9, 1]'
expect 3 'end rulings do not match' "stacking a crease that is not periodic exits 3" -- energy "$C" --set 'structure.cell.crease.x=0.1*sin(2*pi*s) + 0.05*s'
expect 2 'tile 1 has no width at s=' "a cut plane across the crease is refused with its s" -- energy "$C" --set 'structure.cell.offsets=[0.01, 0.3]'
expect 0 'wrote .*shape.png' "shape writes a buckled cylinder" -- shape "$C" --out "$T/cyl"
ok "$PY -c 'import json; d=json.load(open(\"$T/cyl/shape.fold\")); a=d[\"edges_assignment\"]; assert a.count(\"U\") == 0 and a.count(\"M\") == 24*64 and a.count(\"V\") == 7*3*64'" \
  "the buckled cylinder's FOLD file: 24 cells' creases mountains, the 7 x 3 between them valleys (the ring's seam a boundary)"
expect 0 'scanned 3 points \(3 feasible\)' "scan sweeps a structure family over t" -- scan "$C" --set 'structure.cell.crease.x=0.1*t*sin(2*pi*s)' --set 'structure.cell.offsets=[1.3, 1.3]' --x t=0.5:1.5:3 --out "$T/sscan" --quiet
et=$($RUN "$CF" energy "$C" --set 'structure.cell.crease.x=0.1*t*sin(2*pi*s)' --set 'structure.cell.offsets=[1.3, 1.3]' --t 1 | sed -n 's/^total: \([^ ]*\).*/\1/p')
ok "[ -n '$et' ] && grep -q '^1,ok,.*,$et,[0-9.e+-]*,' $T/sscan/scan.csv" "a structure's scan row equals energy --t at the same t, bit for bit"
expect 2 '"structure.order" is not a numeric key of this structure; expected t, material' "a structure scan over a key that is not a number of the cell exits 2, naming the keys" -- scan "$C" --x structure.order=4:8:2 --out "$T/bad"
expect 0 'scanned 3 points \(3 feasible\)' "scan sweeps a structure over a number of its cell (the circle group's offsets)" -- scan "$C" --x structure.cell.offsets.0=0.2:0.4:3 --out "$T/soff" --quiet
eo=$($RUN "$CF" energy "$C" --set 'structure.cell.offsets=[0.4, 0.3]' | sed -n 's/^total: \([^ ]*\).*/\1/p')
ok "[ -n '$eo' ] && grep -q '^0.40000000000000002,ok,.*,$eo,' $T/soff/scan.csv" "a scan row over structure.cell.offsets.0 equals energy with that offset, bit for bit"
Hx=$PROBLEMS/helical.yaml
expect 0 'scanned 3 points \(3 feasible\)' "scan sweeps a named parameter inside a cell's expression" -- scan "$Hx" --x parameters.amp=0.1:0.18:3 --out "$T/pscan" --quiet
ep=$($RUN "$CF" energy "$Hx" --set parameters.amp=0.18 | sed -n 's/^total: \([^ ]*\).*/\1/p')
e0=$($RUN "$CF" energy "$Hx" --set 'structure.cell.crease.x=0.18*sin(pi*s)' | sed -n 's/^total: \([^ ]*\).*/\1/p')
ok "[ -n '$ep' ] && [ '$ep' = '$e0' ] && grep -q '^0.17999999999999999,ok,.*,$ep,' $T/pscan/scan.csv" "a parameter set by --set, by a scan and written as a number in the expression give the same energy, bit for bit"
expect 2 'parameter name "s" is taken by a variable' "a parameter named like a variable is refused" -- energy "$Hx" --set parameters.s=1
expect 2 'parameter name "cos" is taken by a function or constant' "a parameter named like a function is refused" -- energy "$Hx" --set 'parameters={cos: 1}'
expect 2 'the file has no parameter "ampl"' "scanning a parameter the file does not have is refused" -- scan "$Hx" --x parameters.ampl=0:1:2 --out "$T/bad"
expect 2 'unknown variable "ampl" \(allowed: s, t and the file.s parameters' "an expression naming a parameter the file does not have is refused" -- energy "$Hx" --set 'structure.cell.crease.x=ampl*s'
expect 0 'integral path of the structure over parameters.amp' "path runs a structure along a named parameter" -- path "$Hx" --key parameters.amp=0.18 --objective integral --grid 11 --frames 0 --out "$T/ppath"
expect 3 'the folded cells 1 and 2 cross each other near' "a Kresling crease of larger amplitude passes through its neighbour cell in space: exit 3" -- check "$Hx" --set parameters.amp=0.25
expect 3 'no feasible path: the state parameters.amp = .* cross each other' "a path into the crossing states has none, naming the first" -- path "$Hx" --key parameters.amp=0.25 --grid 11 --out "$T/bad"
expect 0 'discrete: g1\^2 g2\^3 = I to' "a helical structure closed by (p*, q*) = (2, 3)" -- energy "$Hx"
expect 0 'helical group: theta1 .* tau2' "energy reports the screws' angles and pitches" -- energy "$Hx"
out=$($RUN "$CF" energy "$Hx" --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys; d=json.load(sys.stdin); assert d[\"helical\"][\"discrete\"]==[2,3]; assert d[\"checks\"][\"crease_mismatch\"] < 1e-12 and d[\"checks\"][\"stack_mismatch\"] < 1e-12'" \
  "the helical JSON names the closing (p*, q*) and the checks"
expect 2 'no cut normal near the given b0 closes the helical group with \(p\*, q\*\) = \(1, 0\)' "an unreachable closure exits 2" -- energy "$Hx" --set 'structure.cell.close=[1, 0]'
expect 2 'expected whole numbers \(p\*, q\*\), not both 0' "a closure (0, 0) is refused" -- energy "$Hx" --set 'structure.cell.close=[0, 0]'
expect 0 'wrote .*shape.fold' "shape writes a helical structure" -- shape "$Hx" --out "$T/helix"
expect 2 'overlaps itself: the group closes with g1\^2 g2\^3 = I, so cells \(p, q\) and \(p \+ 2, q \+ 3\) are the same cell' "copies of a closed helical group that would coincide are refused" -- energy "$Hx" --set 'structure.copies=[3, 4]'
Cf=$PROBLEMS/conformal.yaml
expect 0 'conformal group: eta 1\.6, rotation 0\.29' "energy of a conformal structure reports eta, the rotation and the accumulation point" -- energy "$Cf"
expect 0 'cut-out around the accumulation point: radius 0\.64' "the conformal structure's cut-out is reported" -- energy "$Cf"
out=$($RUN "$CF" energy "$Cf" --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys,math; d=json.load(sys.stdin); c=d[\"conformal\"]; E=d[\"cell\"][\"tile1\"]+d[\"cell\"][\"tile2\"]; assert abs(c[\"energy_scaled\"]-E*sum(1.6**(3*p) for p in range(6))) <= 1e-13*c[\"energy_scaled\"]; assert abs(c[\"energy_uniform\"]-6*E) <= 1e-13*c[\"energy_uniform\"]; assert d[\"total\"]==c[\"energy_scaled\"]; assert d[\"checks\"][\"crease_mismatch\"] < 1e-12 and d[\"checks\"][\"flat_mismatch\"] < 1e-12 and d[\"checks\"][\"isometry\"] < 1e-7; assert d[\"method\"].startswith(\"conical tiles\")'" \
  "the conformal JSON: scaled copies store sum eta^(3p) E, uniform 6 E, the creases match"
ut=$($RUN "$CF" energy "$Cf" --set structure.copy_thickness=uniform | sed -n 's/^total: \([^ ]*\).*/\1/p')
ok "$PY -c 'import json; d=json.loads(\"\"\"$out\"\"\"); assert float(\"$ut\") == d[\"conformal\"][\"energy_uniform\"]'" "copy_thickness: uniform makes the uniform energy the total"
expect 0 'wrote .*shape.fold' "shape writes a conformal structure" -- shape "$Cf" --out "$T/conf"
ok "[ -s $T/conf/flat.vtp ] && [ -s $T/conf/folded.obj ] && [ -s $T/conf/shape.png ]" "the conformal structure's VTK, OBJ and picture are written"
expect 2 'eta = 1\.2 leaves no tile 2 at s=.*expected eta > 1/r0' "an eta too small for tile 2 is refused with its s and the bound" -- energy "$Cf" --set structure.eta=1.2
expect 2 'the cut plane crosses the crease at s=' "a conformal cut across the crease is refused with its s" -- energy "$Cf" --set 'structure.cell.cut.normal=[0.3, 0, 1]'
expect 3 'places cells around the axis, but their end rulings do not match' "cells around the axis of a tilted cut exit 3 (their end rulings cannot match)" -- energy "$Cf" --set 'structure.copies=[3, 2]'
expect 2 'expected scaled .* or uniform' "an unknown copy_thickness is refused" -- energy "$Cf" --set structure.copy_thickness=thin
expect 2 'expected a dilatation eta > 0, eta != 1' "eta = 1 is refused" -- energy "$Cf" --set structure.eta=1
expect 2 'beyond what doubles hold' "conformal copies whose size would overflow are refused" -- energy "$Cf" --set 'structure.copies=[10000, 1]'
expect 0 'scanned 3 points \(3 feasible\)' "scan sweeps a conformal structure over the thickness" -- scan "$Cf" --x material.thickness=0.01:0.03:3 --out "$T/cscan" --quiet
# circle groups on the sheet and on the folded state (Algorithm 4)
Ro=$PROBLEMS/rotation.yaml
expect 0 'rotation groups: the cell spans 1\.0471975512 rad on the sheet and turns by 1\.0471975512 rad folded \(order 6\)' "energy of a rotation structure reports both turns" -- energy "$Ro"
expect 0 'closure g\^6 = I' "and the ring's closure" -- energy "$Ro"
out=$($RUN "$CF" energy "$Ro" --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys,math; d=json.load(sys.stdin); r=d[\"rotation\"]; assert d[\"structure\"]==\"rotation\" and d[\"copies\"]==[6,1]; assert abs(r[\"alpha\"]-(math.pi-2*math.pi/6-r[\"beta\"]))<1e-12; assert abs(d[\"total\"]-6*(d[\"cell\"][\"tile1\"]+d[\"cell\"][\"tile2\"]))<=1e-15*d[\"total\"]; c=d[\"checks\"]; assert c[\"crease_mismatch\"]<1e-12 and c[\"flat_mismatch\"]<1e-12 and c[\"isometry\"]<1e-9 and c[\"developability\"]<1e-14 and c[\"closure\"]<1e-12 and c[\"stack_mismatch\"]==0; assert r[\"rise\"]>0.5'" \
  "the rotation JSON: the folded root on a disc, six cells' energy, every check"
expect 0 'wrote .*shape.fold' "shape writes a rotation structure" -- shape "$Ro" --out "$T/rot"
ok "[ -s $T/rot/flat.vtp ] && [ -s $T/rot/folded.obj ] && [ -s $T/rot/shape.png ]" "the rotation structure's VTK, OBJ and picture are written"
expect 0 'total: 0  ' "the unfolded root of a disc is the flat sheet: no energy" -- energy "$Ro" --set structure.cell.branch=unfolded
expect 0 'buckled cone: .*half angle 1\.01598' "a sector of the sheet closed into a ring is reported as a buckled cone" -- energy "$Ro" --set structure.order=8 --set structure.cell.sheet_angle=0.66758844 --set 'structure.cell.rulings=[-1.3708, 1.3708]' --set parameters.amp=0.03
expect 0 'buckled cone: radius 0\.17836.*half angle 1\.01598.*Delta L/L = -0\.0613' "problems/rotation-cone.yaml: a sector closed into a ring is a cone taller than the smooth one" -- energy "$PROBLEMS/rotation-cone.yaml"
expect 0 'tile 1 thickness 0\.00692144711.*tile 2 thickness 0\.0085777124' "design on a rotation structure: h = h0 (T/E)^(1/3) per tile (E of the six cells' tile 1: 3.0158e-6)" -- design "$Ro" --goal stiffness --target energy:left@0=1e-6 --target energy:right@0=2e-6 --out "$T/rdes"
Rr=$PROBLEMS/rotation-rings.yaml
expect 0 'rings: 4, each eta = 1\.25 times the last' "a rotation cell whose crease ends in its starting direction stacks rings" -- energy "$Rr"
out=$($RUN "$CF" energy "$Rr" --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys; d=json.load(sys.stdin); r=d[\"rotation\"]; assert r[\"rings\"]==4 and abs(r[\"eta\"]-1.25)<1e-14 and r[\"copy_thickness\"]==\"uniform\"; assert abs(d[\"total\"]-32*(d[\"cell\"][\"tile1\"]+d[\"cell\"][\"tile2\"]))<=1e-15*d[\"total\"]; assert d[\"checks\"][\"stack_mismatch\"]<1e-12; assert d[\"cone\"][\"H\"]>0'" \
  "the rings' JSON: 32 cells of one sheet, the rings' loops matched"
out2=$($RUN "$CF" energy "$Rr" --json --set structure.copy_thickness=scaled)
ok "printf '%s' '$out2' | $PY -c 'import json,sys; d=json.load(sys.stdin); E=d[\"cell\"][\"tile1\"]+d[\"cell\"][\"tile2\"]; assert abs(d[\"total\"]-8*E*sum(1.25**(3*q) for q in range(4)))<=1e-14*d[\"total\"]'" "scaled rings store eta^(3q) times the cell"
expect 0 'wrote .*shape.fold' "shape writes the rings" -- shape "$Rr" --out "$T/rings"
Fan=$PROBLEMS/rotation-fan.yaml
expect 0 'turns by 0\.942748336.* rad folded \(an open fan\).*1\.2 rad folded \(given\)' "an open fan's turn follows from the folded rulings' angle alpha" -- energy "$Fan"
# the fan's and the three-key paths compute hundreds of states (minutes under valgrind, where the
# same code runs in test_kpath's string and segment cases under ASan): natively only
if [ -z "${CF_VALGRIND:-}" ]; then
expect 0 'verified true' "path folds the fan over structure.alpha" -- path "$Fan" --key structure.alpha=0.55:1.8 --out "$T/fan"
ok "[ -s $T/fan/path.csv ] && [ -s $T/fan/motion.pvd ] && $PY -c 'import csv; r=list(csv.DictReader(open(\"$T/fan/path.csv\"))); e=[float(x[\"E_total\"]) for x in r]; assert len(e)==201 and all(b>a for a,b in zip(e,e[1:]))'" "the fan's energy rises all along its folding (201 states)"
fi
expect 2 'structure.turn and structure.alpha both set the folded turn' "turn and alpha together are refused" -- energy "$Fan" --set structure.turn=0.9
grep -v sheet_angle "$Fan" > "$T/fan-nosheet.yaml"
expect 2 'rotation-fan-nosheet|fan-nosheet.yaml:.*expected its cells. angle on the sheet too' "a fan without its sheet angle is refused with the file" -- energy "$T/fan-nosheet.yaml"
expect 2 'not a positive turn' "an alpha that turns the cells backwards is refused" -- energy "$Fan" --set structure.alpha=-0.5
expect 2 'structure.alpha and structure.order both set the folded turn' "alpha and order together are refused" -- energy "$Fan" --set structure.order=6
grep -v copies "$Fan" > "$T/fan-nocopies.yaml"
expect 2 'structure.alpha makes an open fan of cells; expected structure.copies too' "a fan without its number of cells is refused" -- energy "$T/fan-nocopies.yaml"
expect 2 'copy_thickness = "thin"; expected scaled .* or uniform \(one sheet\); default uniform' "an unknown copy_thickness of rotation rings is refused with its default" -- energy "$Rr" --set structure.copy_thickness=thin
expect 2 'at s=0\.2.*ruling has length' "a crease leaving the rulings' wedge is refused with its s" -- energy "$Ro" --set 'structure.cell.crease.y=s - 0.5'
expect 2 'no folded state at s=' "a crease the fold would lengthen is refused with its s" -- energy "$Ro" --set 'structure.cell.rulings=[-0.970796, 0.970796]' --set parameters.amp=0
expect 2 'rings of rotation cells stack only when the flat crease ends in the direction it starts' "rings of a crease that turns are refused" -- energy "$Ro" --set 'structure.copies=[6, 2]'
expect 2 'expected folded \(default\) or unfolded' "an unknown branch is refused" -- energy "$Ro" --set structure.cell.branch=up
expect 2 'sheet_angle = 7; expected the cell.s angle on the sheet in \(0, 2 pi\)' "a sheet angle beyond a turn is refused" -- energy "$Ro" --set structure.cell.sheet_angle=7
out=$($RUNH "$CF" scan "$Ro" --x parameters.amp=0.05:0.05:1 --out "$T/rscan" --quiet 2>&1)
row=$(sed -n 2p "$T/rscan/scan.csv" | cut -d, -f5)
out=$($RUN "$CF" energy "$Ro" --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys; assert json.load(sys.stdin)[\"total\"] == float(\"$row\")'" "a scan row of a rotation structure equals its energy, bit for bit"
Co=$PROBLEMS/buckled-cone.yaml
expect 0 'around the axis: 8 cells of 0\.785398163397 rad, a full turn' "a cone's cells close around the axis" -- energy "$Co"
expect 0 'buckled cone: radius 0\.8212.* -> 2\.3455.*Delta L/L = 0\.2771' "energy of a buckled cone reports its radii, heights and shortening" -- energy "$Co"
out=$($RUN "$CF" energy "$Co" --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys; d=json.load(sys.stdin); c=d[\"cone\"]; assert abs(c[\"energy\"]-d[\"total\"]) <= 1e-15*d[\"total\"]; assert abs(d[\"total\"]-32*(d[\"cell\"][\"tile1\"]+d[\"cell\"][\"tile2\"])) <= 1e-14*d[\"total\"]; assert d[\"checks\"][\"stack_mismatch\"] < 1e-12 and 0 < c[\"shortening\"] < 1'" \
  "the cone JSON: 32 cells of a uniform sheet, end rulings matched, 0 < Delta L/L < 1"
expect 2 'places 9 cells of 0\.785398163 rad around the axis: more than a turn, the cells would overlap' "more cells than a turn around a cone are refused" -- energy "$Co" --set 'structure.copies=[4, 9]'
expect 3 'places cells around the axis, but their end rulings do not match' "a crease that is not periodic around the axis exits 3" -- energy "$Co" --set 'structure.cell.crease.x=(1 + 0.02*sin(8*pi*s) + 0.01*s)*cos(pi*s/4)'
expect 2 'the flat sheet would overlap itself' "a cone sheet whose waves add more than a turn of flat angle is refused" -- energy "$Co" --set 'structure.cell.apex=[0, 0, 0.35]' --set 'structure.cell.crease.x=(1 + 0.05*sin(8*pi*s))*cos(pi*s/4)' --set 'structure.cell.crease.y=(1 + 0.05*sin(8*pi*s))*sin(pi*s/4)'
expect 0 'wrote .*shape.png' "shape writes a buckled cone" -- shape "$Co" --out "$T/cone"
Mv=$PROBLEMS/miura-vertex.yaml
expect 0 'crease 4: direction 3\.04159.* \(adjusted to close the sheet\)' "energy of a Miura vertex names the adjusted crease" -- energy "$Mv"
expect 0 'Theorem 5\.1: P1\.\.\.P4 = I to' "the vertex's Theorem 5.1 residual is reported" -- energy "$Mv"
expect 0 'mountains 1, valleys 3' "the vertex folds 3:1" -- energy "$Mv"
expect 0 'folded flat 4 \(the sheet lies on itself' "an axis along the sheet's normal folds every crease flat, reported as such" -- energy "$Mv" --set 'vertex.axis=[0, 1, 0]'
out=$($RUN "$CF" energy "$Mv" --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys; d=json.load(sys.stdin); v=d[\"vertex\"]; assert v[\"mountains\"]==1 and v[\"valleys\"]==3; assert d[\"checks\"][\"theorem_5_1\"] < 1e-12 and d[\"checks\"][\"crease_mismatch\"] < 1e-12; assert abs(sum(v[\"sectors\"])-d[\"total\"]) <= 1e-15*d[\"total\"]'" \
  "the vertex JSON: 1 mountain and 3 valleys, Theorem 5.1 to 1e-12, sectors adding to the total"
expect 0 'wrote .*shape.fold' "shape writes a Miura vertex" -- shape "$Mv" --out "$T/miura"
ok "$PY -c 'import json; d=json.load(open(\"$T/miura/shape.fold\")); a=d[\"edges_assignment\"]; assert a.count(\"M\")==32 and a.count(\"V\")==96 and a.count(\"B\")>0; n=len(d[\"vertices_coords\"]); assert all(0<=i<n for e in d[\"edges_vertices\"] for i in e)'" \
  "the vertex's FOLD file: its creases as 32 mountain and 96 valley edges (64 steps), merged vertices"
ok "[ -s $T/miura/flat.vtp ] && [ -s $T/miura/folded.obj ] && [ -s $T/miura/shape.png ]" "the vertex's VTK, OBJ and picture are written"
expect 0 'curved Miura vertex: 4 creases' "check summarises a vertex" -- check "$Mv"
expect 2 'does not close around the vertex.*Theorem 5\.1' "a vertex that does not close is refused with the angle it misses by" -- energy "$Mv" --set 'vertex.creases.3.adjust=false'
expect 2 'expected a list of an even number of creases' "an odd number of creases is refused" -- energy "$Mv" --set 'vertex.creases=[{direction: -0.6}, {direction: 0.1}, {direction: 3}]'
expect 2 'expected at most one crease with adjust: true' "two adjusted creases are refused" -- energy "$Mv" --set 'vertex.creases.0.adjust=true'
expect 2 'leaves the sheet through its edge' "a crease leaving the sheet is refused with its u" -- energy "$Mv" --set vertex.sheet.width=0.05
expect 0 'scanned 3 points' "scan sweeps a vertex over a crease's direction" -- scan "$Mv" --x vertex.creases.1.direction=0:0.2:3 --out "$T/vscan" --quiet
ev=$($RUN "$CF" energy "$Mv" --set vertex.creases.1.direction=0.2 | sed -n 's/^total: \([^ ]*\).*/\1/p')
ok "[ -n '$ev' ] && grep -q '^0.20000000000000001,ok,.*,$ev,' $T/vscan/scan.csv" "a vertex scan row over a crease direction equals energy with that direction, bit for bit"
expect 2 '"vertex.creases.7.direction" is not a numeric key of this vertex' "a vertex key beyond its creases is refused" -- scan "$Mv" --x vertex.creases.7.direction=0:1:2 --out "$T/bad"
expect 3 'no feasible path: the state vertex.sheet.width = .* leaves the sheet' "a vertex path through invalid states exits 3 naming the state" -- path "$Mv" --key vertex.sheet.width=0.6 --out "$T/bad"
if [ -z "${CF_VALGRIND:-}" ]; then
expect 0 'integral path of the vertex over vertex.creases.0.direction, vertex.creases.1.direction and vertex.sheet.width \(string method' "a vertex path over three keys runs the string method" -- path "$Mv" --key vertex.creases.0.direction=-0.6:-0.7 --key vertex.creases.1.direction=-0.45:0.45 --key vertex.sheet.width=1.5:1.5 --objective integral --grid 5 --frames 2 --scale 1,1,2 --out "$T/k3"
ok "[ -s $T/k3/landscape.png ] && [ -s $T/k3/energy.png ] && [ -s $T/k3/motion.pvd ] && $PY -c 'import json; d=json.load(open(\"$T/k3/path.json\")); assert d[\"keys\"][2]==\"vertex.sheet.width\" and d[\"scale\"]==[1,1,2] and d[\"verified\"] and d[\"value\"] < 1.4177e-08'" "the three-key path's outputs: the keys along the path, the energy, the motion; below the straight line"
fi
expect 2 'at most 6 --key options' "seven keys are refused" -- path "$Mv" --key t=1 --key t=1 --key t=1 --key t=1 --key t=1 --key t=1 --key t=1 --out "$T/k7"
expect 2 '--scale needs S1\[,S2,...\] > 0' "a non-positive scale among several is refused" -- path "$Mv" --key vertex.sheet.width=1.4 --scale 1,0,2 --out "$T/k8"
expect 0 'integral path of the vertex over vertex.creases.1.direction and vertex.sheet.width .*polished' "a vertex path over two keys is polished" -- path "$Mv" --key vertex.creases.1.direction=-0.45:0.45:-0.5:0.5 --key vertex.sheet.width=1.5:1.5:1.2:1.6 --objective integral --grid 11 --frames 2 --out "$T/kvert"
ok "[ -s $T/kvert/frames/frame-0001.obj ] && grep -q 'frames/frame-0001.vtp' $T/kvert/motion.pvd" "the vertex's motion frames"
out=$($RUN "$CF" energy "$Mv" --set vertex.copies=6 --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys; d=json.load(sys.stdin); c=d[\"column\"]; assert c[\"copies\"]==6 and c[\"improper\"] is True and c[\"edge_mismatch\"] < 1e-12; assert abs(d[\"total\"]-6*sum(d[\"vertex\"][\"sectors\"])) <= 1e-14*d[\"total\"]'" \
  "a column of 6 vertex cells: matched edges, an improper generator, 6 times the energy"
expect 0 'wrote .*shape.fold' "shape writes a column of vertex cells" -- shape "$Mv" --set vertex.copies=3 --out "$T/mcol"
ok "$PY -c 'import json; d=json.load(open(\"$T/mcol/shape.fold\")); a=d[\"edges_assignment\"]; assert a.count(\"M\")==32+96+32 and a.count(\"V\")==96+32+96'" "the column's FOLD file: the middle cell, a mirror image, folds 3 M 1 V where its neighbours fold 1 M 3 V; the edges between cells flat"
expect 2 'expected a whole number of cells 1..10000' "fractional vertex copies are refused" -- energy "$Mv" --set vertex.copies=1.5
expect 0 'sectors. thickness: vertex.thickness=\[' "design chooses a vertex's sector thicknesses" -- design "$Mv" --goal stiffness --target energy:left@0=1e-8 --target energy:right@0=1e-8 --out "$T/vdes"
expect 2 "a vertex's thickness is designed in every sector; --tiles .* is for a structure's cell tiles" "design refuses --tiles on a vertex (it was ignored)" -- design "$Mv" --tiles left --goal stiffness --target energy:left@0=1e-8 --out "$T/bad"
out=$($RUN "$CF" energy "$Mv" --set-file "$T/vdes/overrides.txt" --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys; d=json.load(sys.stdin); assert abs(d[\"total\"]-2e-8) < 1e-20'" "energy with the designed sectors meets the targets' total"
expect 2 'expected a list of 4 thicknesses, one per sector' "a sector thickness list of the wrong length is refused" -- energy "$Mv" --set 'vertex.thickness=[0.01, 0.02]'
# a curved Miura vertex whose rulings close into loops (vertex.loops: Algorithm 6)
Ml=$PROBLEMS/miura-loops.yaml
expect 0 'curved Miura vertex with ruling loops: 4 creases, s in \[0, 1\]' "check summarises a vertex with ruling loops" -- check "$Ml"
expect 0 'mountains 3, valleys 1' "the loop vertex's tangent cone folds 3:1" -- energy "$Ml"
expect 0 'loop condition \|G - 1\| .*Theorem 5\.1: P1\.\.\.P4 = I to' "energy reports the loop vertex's checks" -- energy "$Ml"
out=$($RUN "$CF" energy "$Ml" --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys; d=json.load(sys.stdin); v=d[\"vertex\"]; c=d[\"checks\"]; assert v[\"loops\"] is True and v[\"mountains\"]==3 and v[\"valleys\"]==1; assert c[\"loop_condition\"] < 1e-9 and c[\"developability\"] < 1e-9 and c[\"isometry\"] < 1e-9 and c[\"theorem_5_1\"] < 1e-8; assert abs(sum(v[\"tiles\"])-d[\"total\"]) <= 1e-15*d[\"total\"]; assert abs(v[\"creases\"][1][\"fold_angle\"]-0.8) < 1e-12'" \
  "the loop vertex JSON: 3:1, the loop condition, developability and isometry to 1e-9, Theorem 5.1 to 1e-8, tiles adding to the total, the given fold"
expect 0 'wrote .*shape.fold' "shape writes a vertex with ruling loops" -- shape "$Ml" --out "$T/mloops"
ok "$PY -c 'import json; d=json.load(open(\"$T/mloops/shape.fold\")); a=d[\"edges_assignment\"]; assert a.count(\"M\")==3*64 and a.count(\"V\")==64 and a.count(\"U\")==0; n=len(d[\"vertices_coords\"]); assert all(0<=i<n for e in d[\"edges_vertices\"] for i in e)'" \
  "the loop vertex's FOLD file: three mountain creases and one valley of 64 edges each, no degenerate edge at the vertex"
ok "[ -s $T/mloops/flat.vtp ] && [ -s $T/mloops/folded.obj ] && [ -s $T/mloops/shape.png ]" "the loop vertex's VTK, OBJ and picture are written"
expect 0 'scanned 3 points \(3 feasible\)' "scan sweeps a loop vertex over its fold" -- scan "$Ml" --x vertex.loops.fold=0.6:0.8:3 --out "$T/lscan" --quiet
ev=$($RUN "$CF" energy "$Ml" --set vertex.loops.fold=0.7 | sed -n 's/^total: \([^ ]*\).*/\1/p')
ok "[ -n '$ev' ] && grep -q '^0.69999999999999996,ok,.*,$ev,' $T/lscan/scan.csv" "a loop vertex scan row equals energy at that fold, bit for bit"
expect 0 'scanned 2 points \(2 feasible\)' "scan sweeps a loop vertex over its bending (a number in the file replaces the expression)" -- scan "$Ml" --x vertex.loops.bending=0.1:0.2:2 --out "$T/lscan2" --quiet
expect 0 'barrier path of the vertex over vertex.loops.fold' "path follows a loop vertex over its fold" -- path "$Ml" --key vertex.loops.fold=0.6:0.8 --out "$T/lpath"
ok "$PY -c 'import json; d=json.load(open(\"$T/lpath/path.json\")); assert d[\"verified\"]' && [ -s $T/lpath/motion.pvd ]" "the loop vertex's path is re-checked and its motion written"
expect 0 'sectors. thickness: vertex.thickness=\[' "design chooses a loop vertex's tile thicknesses" -- design "$Ml" --goal stiffness --target energy:left@0=1e-7 --target energy:right@0=1e-7 --out "$T/ldes"
out=$($RUN "$CF" energy "$Ml" --set-file "$T/ldes/overrides.txt" --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys; d=json.load(sys.stdin); assert abs(d[\"total\"]-2e-7) < 1e-18'" "energy with the designed tiles meets the targets' total"
expect 3 'crease 1 folds flat at s=0\.08' "too much bending exits 3 naming the crease and the s where it folds flat" -- energy "$Ml" --set vertex.loops.bending=6
expect 3 'no feasible path: the state vertex.loops.fold = .* crease 1 folds flat' "a loop vertex path through a state that unfolds exits 3 naming it" -- path "$Ml" --key vertex.loops.fold=0.8:1.2 --out "$T/bad"
expect 2 'expected a list of 4 speeds, one per crease' "three speeds are refused" -- energy "$Ml" --set 'vertex.loops.speeds=[1, 1, 1]'
expect 3 'the rulings of tile 4 meet at s=0\.00399' "a tile whose rulings meet (its edge of regression reached) exits 3 naming the tile and the s" -- energy "$Ml" --set 'vertex.loops.sectors=[1.29, 1.23, 1.61]' --set vertex.loops.fold=0.0896 --set vertex.loops.branch=-1 --set vertex.loops.bending=-2.74681 --set 'vertex.loops.speeds=[1, 1, 1, 1]'
expect 3 'at the vertex: crease 1 unfolds at s=0' "a tangent cone with a crease all but unfolded exits 3 naming the crease" -- energy "$Ml" --set 'vertex.loops.sectors=[1.57954, 1.43417, 1.52023]' --set vertex.loops.fold=0.000325663 --set vertex.loops.branch=-1
expect 2 'vertex.loops.branch = 2; expected 1 or -1' "a branch other than 1 or -1 is refused" -- energy "$Ml" --set vertex.loops.branch=2
expect 2 'vertex.loops.sectors.1 = 3.5; expected an angle in \(0, pi\)' "a sector wider than pi is refused" -- energy "$Ml" --set vertex.loops.sectors.1=3.5
expect 2 'vertex.loops.fold: no tangent cone with this fold' "a fold the tangent cone cannot make is refused" -- energy "$Ml" --set 'vertex.loops.sectors=[1.5, 1.5, 0.4]' --set vertex.loops.fold=2.5
expect 2 'vertex.loops.speeds.2 = .* at s=0\.5.*expected a speed > 0' "a speed that vanishes along s is refused with the s" -- energy "$Ml" --set 'vertex.loops.speeds.2=0.5 - s'
expect 2 'unknown key "copies" in "vertex"; expected one of: loops, thickness' "copies are refused on a loop vertex" -- energy "$Ml" --set vertex.copies=2
expect 2 '"vertex.creases.0.direction" is not a numeric key of this vertex; expected .*vertex.loops.fold' "a reflection vertex's key on a loop vertex is refused, listing the loop keys" -- scan "$Ml" --x vertex.creases.0.direction=0:1:2 --out "$T/bad"
# a given flat sheet with ruling loops folding (vertex.loops.flat)
Mf=$PROBLEMS/miura-sheet.yaml
expect 0 'curved Miura vertex with ruling loops \(a given flat sheet folding\)' "energy names a given flat sheet folding" -- energy "$Mf"
out=$($RUN "$CF" energy "$Mf" --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys; d=json.load(sys.stdin); v=d[\"vertex\"]; c=d[\"checks\"]; assert v[\"given\"]==\"flat sheet\" and v[\"creases\"][0][\"speed_end\"]==1; assert all(abs(k-0.6)<1e-12 for k in v[\"creases\"][1][\"flat_curvature\"]); assert c[\"loop_condition\"] < 1e-9 and c[\"isometry\"] < 1e-9'" \
  "the sheet's JSON: crease 1 at speed 1, crease 2 curving 0.6 on the sheet at both ends as given, the loop condition and the isometry to 1e-9"
expect 0 'barrier path of the vertex over vertex.loops.fold' "path folds the given sheet over its fold angle" -- path "$Mf" --key vertex.loops.fold=0.05:0.7 --out "$T/sheet"
ok "$PY -c 'import csv; r=list(csv.DictReader(open(\"$T/sheet/path.csv\"))); E=[float(x[\"E_total\"]) for x in r]; assert all(e>0 for e in E) and all(b>a for a,b in zip(E,E[1:]))'" "the sheet's energy grows along its folding"
e1=$($RUN "$CF" energy "$Mf" --set 'vertex.loops.fold=0.7*t' --t 0.5 | sed -n 's/^total: \([^ ]*\).*/\1/p')
e2=$($RUN "$CF" energy "$Mf" --set vertex.loops.fold=0.35 | sed -n 's/^total: \([^ ]*\).*/\1/p')
ok "[ -n '$e1' ] && [ '$e1' = '$e2' ]" "a fold given as an expression in t folds the sheet at that t (bit for bit the fold's number)"
expect 0 'scanned 4 points \(4 feasible\)' "scan over t folds the sheet when its fold is an expression in t" -- scan "$Mf" --set 'vertex.loops.fold=0.7*t' --x t=0.25:1:4 --out "$T/tsheet" --quiet
ok "grep -q '^0.5,ok,.*,$e1,' $T/tsheet/scan.csv" "the scan's row at t = 0.5 equals energy there, bit for bit"
expect 0 'profile design of the vertex.s sectors' "design fits the sheet's energy along its folding to a profile by the tiles' thicknesses" -- design "$Mf" --set 'vertex.loops.fold=0.7*t' --t 1 --goal profile --profile '2e-7*t^2' --path 0.1:1:8 --out "$T/sdes"
ok "$PY -c 'import json; d=json.load(open(\"$T/sdes/design.json\")); assert d[\"verified\"]' && [ -s $T/sdes/energy.png ]" "the sheet's profile design is re-checked by the engine, its picture written"
expect 2 'bad expression at "vertex.loops.fold".*expected a number or an expression in t' "a fold in s is refused" -- energy "$Mf" --set 'vertex.loops.fold=0.7*s'
expect 2 'gives flat together with speeds; expected either flat' "flat together with speeds is refused" -- energy "$Mf" --set 'vertex.loops.speeds=[1, 1, 1, 1]'
expect 2 'expected a list of 4 flat curvatures' "three flat curvatures are refused" -- energy "$Mf" --set 'vertex.loops.flat=[0.1, 0.6, 0.15]'
expect 3 'the sheet cannot fold so at s=0: crease 2 would have to run backwards' "a flat crease curving against the fold exits 3 naming it" -- energy "$Mf" --set vertex.loops.flat.1=-0.6
expect 3 'the rulings of tile 1 meet near s=0\.6886.*expected other flat curvatures or a smaller fold' "a given sheet whose tile's rulings meet exits 3 naming the tile and the s where CVODES stopped" -- energy "$Mf" --set 'vertex.loops.sectors=[1.46, 0.739, 1.77]' --set vertex.loops.fold=-0.243 --set vertex.loops.branch=-1 --set 'vertex.loops.flat=[0.539, 1.24, 0.0981, -0.72]'
expect 3 'crease 1 folds flat near s=0\.0912.*expected other flat curvatures or folds' "a given sheet whose crease folds flat exits 3 naming the crease and the s" -- energy "$Mf" --set 'vertex.loops.sectors=[1.18, 1.13, 1.51]' --set vertex.loops.fold=-1.08 --set vertex.loops.branch=-1 --set 'vertex.loops.flat=[0.823, 1.82, 0.521, -0.975]'
expect 2 '"vertex.loops.bending" is not a numeric key of this vertex; expected .*vertex.loops.flat.k' "a designed vertex's key on a given sheet is refused" -- scan "$Mf" --x vertex.loops.bending=0:1:2 --out "$T/bad"
# a loop vertex as the unit cell of a doubly periodic sheet (vertex.loops.cell)
Mc=$PROBLEMS/miura-cell.yaml
expect 0 'the unit cell of a doubly periodic sheet: 4 x 3 cells' "check summarises a loop cell" -- check "$Mc"
expect 0 'cell: the cells meet smoothly: fold' "energy of the cell structure: axis smooth joins the cells without a fold" -- energy "$Mc"
expect 0 'total: .*\(12 cells x ' "the structure's total is 12 cells' energy" -- energy "$Mc"
out=$($RUN "$CF" energy "$Mc" --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys; d=json.load(sys.stdin); c=d[\"cell\"]; assert c[\"copies\"]==[4,3]; assert c[\"parallelogram\"] < 1e-12 and c[\"generators\"] < 1e-12; assert max(abs(f) for f in c[\"side_folds\"]) < 1e-9; assert c[\"speed_factors\"][0]==1 and c[\"speed_factors\"][2]!=1; assert abs(d[\"total\"]-12*sum(d[\"vertex\"][\"tiles\"])) <= 1e-15*d[\"total\"]'" \
  "the cell's JSON: copies, a parallelogram, screws placing the corners, smooth sides, fitted speeds, 12 cells' energy"
expect 0 'along straight creases: fold -?[1-9]' "an axis angle other than smooth folds the cells across their sides" -- energy "$Mc" --set vertex.loops.cell.axis=2.5
expect 0 'wrote .*shape.fold' "shape writes the cell structure" -- shape "$Mc" --out "$T/mcell" --ns 16 --nv 2
ok "[ \$(grep -c '^v ' $T/mcell/folded.obj) -eq $(( 12 * 4 * 17 * 3 )) ]" "the OBJ holds 12 cells of 4 tiles"
ok "$PY -c 'import json; d=json.load(open(\"$T/mcell/shape.fold\")); a=d[\"edges_assignment\"]; assert a.count(\"M\")==12*3*16 and a.count(\"V\")==12*16 and a.count(\"U\")==0, (a.count(\"M\"), a.count(\"V\"))'" \
  "the cells' FOLD: 3 mountains and 1 valley per cell, the smooth sides no creases"
expect 0 'wrote .*shape.fold' "shape writes cells that fold across their sides" -- shape "$Mc" --set vertex.loops.cell.axis=2.5 --set 'vertex.loops.cell.copies=[2, 2]' --out "$T/mcell2" --ns 16 --nv 2
ok "$PY -c 'import json; d=json.load(open(\"$T/mcell2/shape.fold\")); a=d[\"edges_assignment\"]; assert a.count(\"M\")+a.count(\"V\")==4*4*16+4*2, (a.count(\"M\"), a.count(\"V\"))'" \
  "folded sides are creases in the FOLD file (4 inner sides of 2 edges besides the curved creases)"
expect 3 'the folded tiles cross each other near .*: the sheet of 4 x 3 cells would pass through itself; expected fewer copies, another vertex.loops.cell.axis' "cells that cross each other are refused (exit 3)" -- energy "$Mc" --set vertex.loops.cell.axis=0
expect 0 'volume 0\.19492' "design of the cell structure's thicknesses counts its 12 cells (the volume of 12 parallelograms x 0.01)" -- design "$Mc" --goal stiffness --target energy@0=4e-7 --out "$T/cdes"
ev=$($RUN "$CF" energy "$Mc" --set-file "$T/cdes/overrides.txt" --json | $PY -c 'import json,sys; print(json.load(sys.stdin)["total"])')
ok "$PY -c 'assert abs($ev - 4e-7) <= 1e-6*4e-7'" "the designed cell structure stores the target total 4e-7 (goal-tol 1e-6)"
expect 0 'scanned 5 points \(4 feasible\)' "scan sweeps the cell's axis angle: the energy stays, the copies cross at 2.9" -- scan "$Mc" --x vertex.loops.cell.axis=2.5:2.9:5 --out "$T/cscan" --quiet
ok "grep -q '^2.5,ok,' $T/cscan/scan.csv && grep -q '^2.8999999999999999,tiles,' $T/cscan/scan.csv && $PY -c 'import csv; r=[x for x in csv.DictReader(open(\"$T/cscan/scan.csv\")) if x[\"status\"]==\"ok\"]; assert all(abs(float(x[\"E_left\"])+float(x[\"E_right\"])-float(x[\"E_total\"]))<=1e-15*float(x[\"E_total\"]) for x in r)'" \
  "the axis scan's rows: sides summing to the total (12 cells each), the crossing state recorded"
expect 3 'from a parallelogram' "a cell without fit whose loop is no parallelogram is refused (exit 3)" -- energy "$Mc" --set 'vertex.loops.cell={copies: [2, 2]}'
expect 2 'vertex.loops.cell.fit.1 = 2; expected different speeds among 0..3' "fitting one speed twice is refused" -- energy "$Mc" --set 'vertex.loops.cell.fit=[2, 2]'
expect 0 'a rectangle \(speeds 1, 2 and 3 scaled by' "three fitted speeds make the flat cell a rectangle (the paper's reference cell)" -- energy "$Mc" --set 'vertex.loops.cell.fit=[1, 2, 3]'
expect 2 'vertex.loops.cell.copies.0 = 0; expected a whole number of cells' "zero copies are refused" -- energy "$Mc" --set 'vertex.loops.cell.copies=[0, 3]'
expect 2 '"foo" at "vertex.loops.cell.axis" is not a number' "an axis that is neither smooth nor a number is refused" -- energy "$Mc" --set vertex.loops.cell.axis=foo
expect 2 'gives cell together with flat' "a given flat sheet cannot be a cell" -- energy "$Mf" --set 'vertex.loops.cell={copies: [2, 2]}'
Mt=$PROBLEMS/miura-tube.yaml
expect 0 'cell: closed by varying fold 0\.3 -> 0\.575318.* g_A\^1 g_B\^-2 = I to' "close rolls the cell up into a tube, naming what it varied" -- energy "$Mt"
out=$($RUN "$CF" energy "$Mt" --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys; d=json.load(sys.stdin); c=d[\"cell\"]; k=c[\"close\"]; assert k[\"pq\"]==[1,-2] and k[\"vary\"]==[\"fold\",\"bending\"] and k[\"from\"]==[0.3,1] and k[\"misfit\"] < 1e-10; assert c[\"closes\"] is True; assert c[\"copies\"]==[1,16]'" \
  "the tube's JSON: the closing pair, what was varied from what to what, the closure's misfit"
expect 3 'copies = \[2, 3\] places a cell twice: the group closes, g_A\^1 g_B\^-2 = I; expected at most' "copies beyond the closed group's period are refused" -- energy "$Mt" --set 'vertex.loops.cell.copies=[2, 3]'
expect 2 '"vertex.loops.fold" is solved by vertex.loops.cell.close \(vary: fold\)' "a varied quantity is no scan key" -- scan "$Mt" --x vertex.loops.fold=0.3:0.4:2 --out "$T/bad"
expect 2 'gives close without vary' "close without vary is refused" -- energy "$Mc" --set 'vertex.loops.cell.close=[1, -2]'
expect 2 'vary.1 = "axis"; expected two different quantities' "varying the axis of a smooth cell is refused" -- energy "$Mt" --set 'vertex.loops.cell.vary=[fold, axis]'
expect 2 'vary.0 = "twist"; expected two different quantities' "an unknown quantity to vary is refused" -- energy "$Mt" --set 'vertex.loops.cell.vary=[twist, fold]'
expect 2 'close.1 = 0; expected integers p\*, q\*' "a closing pair (0, 0) is refused" -- energy "$Mt" --set 'vertex.loops.cell.close=[0, 0]'
expect 2 'scaling speeds 2 and 3 leaves the outer loop 0\.0[0-9]* from a parallelogram' "speeds that cannot fit the loop (the vertex folds flat before) are refused naming them" -- energy "$Ml" --set 'vertex.loops.cell={copies: [2, 2], fit: [2, 3]}'
$RUNH "$CF" scan "$Co" --x material.thickness=0.01:0.02:20 --threads 1 --out "$T/cth1" --quiet > /dev/null 2>&1
$RUNH "$CF" scan "$Co" --x material.thickness=0.01:0.02:20 --threads 2 --out "$T/cth2" --quiet > /dev/null 2>&1
ok "[ -s $T/cth1/scan.csv ] && cmp -s $T/cth1/scan.csv $T/cth2/scan.csv" "a cone scan on 2 threads equals the one on 1 thread (each thread its own copy of the cell)"
expect 0 'scanned 5 points \(3 feasible\)' "scan sweeps a vertex over t (the sheet bending more), infeasible states recorded" -- scan "$Mv" --set 'vertex.sheet.directrix.y=0.3*t*(1 - cos(s))' --x t=0.5:1.5:5 --out "$T/vscan" --quiet
ev=$($RUN "$CF" energy "$Mv" --set 'vertex.sheet.directrix.y=0.3*t*(1 - cos(s))' --t 0.75 | sed -n 's/^total: \([^ ]*\).*/\1/p')
ok "[ -n '$ev' ] && grep -q '^0.75,ok,.*,$ev,[0-9.e+-]*,' $T/vscan/scan.csv && grep -q '^1.5,invalid,' $T/vscan/scan.csv" "a vertex's scan row equals energy --t bit for bit; a crease leaving the sheet is an invalid row"
expect 0 'gradient vs FD [0-9.e-]+; verified true' "design chooses a structure's tile thicknesses for energy targets" -- design "$S" --goal stiffness --target energy:left@0=1e-6 --target energy:right@0=2e-6 --out "$T/sdes"
ok "[ -s $T/sdes/design.json ] && [ -s $T/sdes/design.csv ] && grep -q '^structure.cell.thickness=' $T/sdes/overrides.txt" "the structure design writes design.json, design.csv and overrides.txt"
out=$($RUN "$CF" energy "$S" --set-file "$T/sdes/overrides.txt" --json)
ok "printf '%s' '$out' | $PY -c 'import json,sys; d=json.load(sys.stdin); t=[x[\"energy\"] for x in d[\"tiles\"]]; assert abs(t[0]-1e-6) < 1e-15 and abs(t[1]-2e-6) < 1e-15'" "energy with the designed thickness meets both targets (1e-9 relative)"
expect 0 'rms misfit to E\*\(t\) 1\.6616.* -> 0\.06948' "a structure's energy profile E*(t) over a family" -- design "$C" --set 'structure.cell.crease.x=0.1*t*sin(2*pi*s)' --set 'structure.cell.offsets=[1.3, 1.3]' --goal profile --profile '5e-6*t^2' --path 0.5:1.5:6 --out "$T/sdes2"
ok "[ -s $T/sdes2/energy.png ]" "the profile design draws E(t) against the target"
expect 2 'a structure has no branches' "the branch goal is refused for a structure" -- design "$S" --out "$T/bad"
expect 3 'the targets are not reached' "a structure target beyond the thickness bounds exits 3" -- design "$S" --goal stiffness --target energy@0=1 --out "$T/sdes3"
expect 2 'expected the two tiles. thickness > 0' "a non-positive cell thickness is refused" -- energy "$S" --set 'structure.cell.thickness=[0.02, 0]'
expect 2 'more than 2e7; expected fewer copies' "a structure mesh too large for memory is refused" -- shape "$S" --set 'structure.copies=[2000, 2000]' --out "$T/bad"
expect 2 'a path of a structure runs over its numeric keys: give --key' "path on a structure needs its keys" -- path "$S" --out "$T/bad"
expect 0 'integral path of the structure over structure.cell.tile1.length .*segment' "path moves a structure along one key (a segment)" -- path "$S" --key structure.cell.tile1.length=0.8 --objective integral --grid 21 --frames 3 --out "$T/kseg"
ok "$PY -c 'import json; d=json.load(open(\"$T/kseg/path.json\")); assert d[\"verified\"] and d[\"keys\"]==[\"structure.cell.tile1.length\"] and d[\"from\"]==[0.5] and d[\"to\"]==[0.8]; assert abs(d[\"value\"]-d[\"reference\"]) <= 1e-12*d[\"value\"]'" \
  "path.json: the key, the file's value as the start, verified; tile 1's energy is linear in its length, so the trapezoid is exact"
ok "[ -s $T/kseg/path.csv ] && head -1 $T/kseg/path.csv | grep -q '^u,structure.cell.tile1.length,status,E_left,E_right,E_total$' && [ -s $T/kseg/motion.pvd ] && [ -s $T/kseg/frames/frame-0002.vtp ]" \
  "the segment's path.csv columns and the motion's frames"
expect 0 'grid [0-9]+ x [0-9]+ \([0-9]+ valid states\), reference' "path searches a structure over two keys" -- path "$S" --key structure.cell.tile1.length=0.5:0.8:0.4:0.9 --key structure.cell.tile2.angle_start=0.8:0.6:0.5:0.9 --objective integral --grid 7 --frames 0 --out "$T/kgrid"
ok "[ -s $T/kgrid/landscape.png ] && [ -s $T/kgrid/energy.png ]" "the landscape and energy pictures of a structure's path"
expect 2 'the start and the end are equal; expected the box' "two keys need a box when one does not move" -- path "$S" --key structure.cell.tile1.length=0.8 --key structure.cell.tile2.angle_start=0.8 --out "$T/bad"
expect 2 '\-\-grid needs an integer in 5\.\.2001' "path refuses a grid too coarse to search" -- path "$S" --key structure.cell.tile1.length=0.8 --grid 3 --out "$T/bad"
expect 2 '\-\-scale needs S1\[,S2,...\] > 0' "path refuses a metric scale that is not positive" -- path "$S" --key structure.cell.tile1.length=0.8 --scale 0 --out "$T/bad"
expect 2 'is not a numeric key of this structure' "path refuses a key the structure does not have" -- path "$S" --key structure.cell.apex.0=1 --out "$T/bad"
expect 2 '\-\-key is for structures and vertices' "--key on a single crease is refused" -- path "$A" --key t=1 --out "$T/bad"

printf '%d passed, %d failed\n' "$pass" "$fail"
[ "$fail" -eq 0 ]
