#!/bin/bash
# curvefold scan end to end: every grid value equals the single-point energy bit for bit,
# bad axes fail before any work, threads and MPI ranks give identical files, a scan killed
# with SIGKILL and resumed equals an uninterrupted one, and the pictures are written; scan.nc
# opens in xarray and VTK with scan.csv's values bit for bit (tests/check_netcdf.py), scan.csv is
# written by default up to 100000 points and on --csv, chunks/ goes after a finished scan.
# usage: test_scan_cli.sh CURVEFOLD PROBLEMS_DIR
set -u
CF=$1
PROBLEMS=$2
PY=/usr/bin/python3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
RUN=""
if [ -n "${CF_VALGRIND:-}" ]; then
  RUN="valgrind -q --error-exitcode=99 --leak-check=full --show-possibly-lost=no --errors-for-leak-kinds=definite,indirect --suppressions=$(dirname "$0")/valgrind.supp"
fi
pass=0
fail=0
ok() { if eval "$1"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $2"; fi; }
W=$PROBLEMS/wavy.yaml
A=$PROBLEMS/annulus.yaml

# every grid value is the single-point energy, bit for bit (%.17g round-trips doubles)
$RUN "$CF" scan "$W" --x crease.folded.tau=-0.4:0.4:5 --y t=0.5:1:3 --out "$T/w" --quiet > /dev/null
ok "[ -s $T/w/scan.csv ] && [ -s $T/w/scan.json ] && [ -s $T/w/scan.nc ]" "a 2-D scan writes scan.nc, scan.csv and scan.json"
ok "[ ! -e $T/w/chunks ]" "a finished scan removes its chunks"
ok "[ -s $T/w/total.png ] && [ -s $T/w/left.png ] && [ -s $T/w/right.png ]" "a 2-D scan draws total, left and right maps"
# the maps as Pillow reads them: whole PNGs, each cell in its colour, the colour bar, the text;
# one scan without causes (wavy: no symmetry, a flipped axis shows), one with (the annulus)
$PY "$(dirname "$0")/check_maps.py" "$T/w" > "$T/maps.log" 2>&1; rc=$?
ok "[ $rc -eq 0 ]" "the wavy scan's maps: cells in their colours, colour bar, title and labels ($(tail -c 400 "$T/maps.log"))"
$RUN "$CF" scan "$A" --x crease.folded.kappa=1:2:120 --y crease.folded.tau=-1:1:90 --out "$T/amap" --quiet > /dev/null
$PY "$(dirname "$0")/check_maps.py" "$T/amap" > "$T/maps.log" 2>&1; rc=$?
ok "[ $rc -eq 0 ]" "the annulus maps: feasible cells in the palette, the causes in their greys ($(tail -c 400 "$T/maps.log"))"
# seven causes: the key wraps into rows within the canvas (found by review: one row ran off both sides)
$RUN "$CF" scan "$W" --x crease.folded.kappa=-3:3:41 --y crease.reference.kappa0=-3:3:41 --no-csv --out "$T/causes" --quiet > /dev/null
ok "$PY -c \"
from PIL import Image
im = Image.open('$T/causes/total.png').convert('RGB')
dark = lambda x, y: max(im.getpixel((x, y))) < 110
edge = [(x, y) for y in range(740, 800) for x in list(range(0, 6)) + list(range(994, 1000)) if dark(x, y)]
key = sum(dark(x, y) for y in range(760, 800) for x in range(0, 1000, 2))
assert not edge and key > 300, (edge[:5], key)
\"" "a key of seven causes wraps into rows within the canvas"
# a long UTF-8 file name with quotes: the title is cut at a character and the maps are whole PNGs
U="$T/ünï'cödé \"q\" 折り紙 $(printf 'é%.0s' $(seq 1 95)).yaml"
cp "$A" "$U"
$RUN "$CF" scan "$U" --x crease.folded.kappa=1:2:8 --y crease.folded.tau=-1:1:6 --out "$T/utf" --quiet > /dev/null 2>&1; rc=$?
ok "[ $rc -eq 0 ] && $PY -c \"from PIL import Image; [Image.open('$T/utf/' + n + '.png').verify() for n in ('total', 'left', 'right')]\"" "a long UTF-8 file name with quotes gives whole maps ($rc)"
# a bitmap font (1 bit a pixel) is refused, not read past its bitmaps
$PY -c "
g = ['STARTCHAR A', 'ENCODING 65', 'SWIDTH 533 0', 'DWIDTH 8 0', 'BBX 8 15 0 -3', 'BITMAP'] + ['FF'] * 15 + ['ENDCHAR']
open('$T/box.bdf', 'w').write('\\n'.join(['STARTFONT 2.1', 'FONT -misc-box-medium-r-normal--15-150-75-75-c-80-iso10646-1', 'SIZE 15 75 75',
    'FONTBOUNDINGBOX 8 15 0 -3', 'STARTPROPERTIES 2', 'FONT_ASCENT 12', 'FONT_DESCENT 3', 'ENDPROPERTIES', 'CHARS 1'] + g + ['ENDFONT', '']))"
out=$(CURVEFOLD_FONT=$T/box.bdf $RUN "$CF" scan "$A" --x crease.folded.kappa=1:2:8 --y crease.folded.tau=-1:1:6 --out "$T/bdf" --quiet 2>&1); rc=$?
ok "[ $rc -eq 0 ] && printf '%s' \"\$out\" | grep -q 'warning: no pictures' && [ -z \"\$(ls $T/bdf | grep -E 'png|tmp')\" ]" "a bitmap font is refused: no maps, a warning ($rc: $out)"
# the files of a scan on many threads keep the umask (it was read by setting it, racing between threads)
(umask 022; $RUN "$CF" scan "$A" --x crease.folded.kappa=1:2:30 --y crease.folded.tau=-1:1:30 --chunk 1 --threads 2 --keep-chunks --no-plots --out "$T/umask" --quiet > /dev/null)
ok "[ -z \"\$(find $T/umask -type f -perm -o=w)\" ] && [ \$(ls $T/umask/chunks | wc -l) -eq 900 ]" "900 chunks written on 2 threads keep the umask 022"
# no font: the scan succeeds with a warning and without maps (none half-written, no temporary)
out=$(CURVEFOLD_FONT=/nonexistent/font.ttf $RUN "$CF" scan "$W" --x crease.folded.tau=-0.4:0.4:5 --y t=0.5:1:3 --out "$T/nofont" --quiet 2>&1); rc=$?
ok "[ $rc -eq 0 ] && printf '%s' \"\$out\" | grep -q 'warning: no pictures' && [ -s $T/nofont/scan.nc ] && [ -z \"\$(ls $T/nofont | grep -E 'png|tmp')\" ]" "without its font a scan warns and draws no maps ($rc: $out)"
rows=$(tail -n +2 "$T/w/scan.csv" | awk 'NR % 4 == 1')
n=0
while IFS=, read -r tau t status el er et rest; do
  [ "$status" = ok ] || continue
  json=$($RUN "$CF" energy "$W" --set "crease.folded.tau=$tau" --t "$t" --json)
  got=$(printf '%s' "$json" | $PY -c 'import json,sys; d=json.load(sys.stdin); print(repr(d["total"]), repr(d["tiles"][0]["energy"]))')
  want=$($PY -c "print(repr($et), repr($el))")
  ok "[ \"$got\" = \"$want\" ]" "grid point tau=$tau t=$t equals curvefold energy bit for bit"
  n=$((n + 1))
done <<< "$rows"
ok "[ $n -ge 3 ]" "at least 3 grid points were compared with curvefold energy"

# bad axes: exit 2 with a message, before any work (no output folder)
bad() {
  local pat=$1 what=$2
  shift 2
  out=$($RUN "$CF" scan "$A" "$@" --out "$T/bad" 2>&1)
  rc=$?
  ok "[ $rc -eq 2 ] && printf '%s' \"\$out\" | grep -qE -- \"$pat\" && [ ! -e $T/bad ]" "$what (exit $rc: $out)"
}
bad 'unknown key .crease.folded.kapa.' "an unknown axis key is refused" --x crease.folded.kapa=1:2:3
bad '.branch. is not a numeric key' "a non-numeric axis key is refused" --x branch=1:2:3
bad 'N must be an integer >= 1' "n < 1 is refused" --x crease.folded.kappa=1:2:0
bad 'A > B' "a > b with n > 1 is refused" --x crease.folded.kappa=2:1:5
bad 'A and B must be finite' "NaN in an axis is refused" --x crease.folded.kappa=nan:2:5
bad 'radius = -0.5 must be > 0' "an axis value out of the key's range is refused" --x tiles.left.boundary.circle.radius=-0.5:0.5:3
bad 'not KEY=A:B:N|is not A:B:N' "a malformed axis is refused" --x crease.folded.kappa=1:2
bad 'needs at least one axis' "a scan without axes is refused"

# 1 and 2 threads: identical files
$RUN "$CF" scan "$A" --x crease.folded.kappa=1:2:40 --y crease.folded.tau=-1:1:30 --threads 1 --out "$T/t1" --quiet > /dev/null
$RUN "$CF" scan "$A" --x crease.folded.kappa=1:2:40 --y crease.folded.tau=-1:1:30 --threads 2 --out "$T/t2" --quiet > /dev/null
ok "cmp -s $T/t1/scan.csv $T/t2/scan.csv && cmp -s $T/t1/scan.json $T/t2/scan.json && cmp -s $T/t1/scan.nc $T/t2/scan.nc" "1 and 2 threads write identical scan.csv, scan.json and scan.nc"
ok "$PY -c 'import json; d=json.load(open(\"$T/t1/scan.json\")); assert d[\"points\"]==1200; assert d[\"axes\"][0][\"key\"]==\"crease.folded.kappa\"; assert d[\"status_counts\"][\"ok\"]>0 and d[\"status_counts\"][\"cross\"]>0 and d[\"status_counts\"][\"flat\"]==30'" \
  "scan.json records the grid, the axes and the counts per status"

# 1-D scan: a line plot
$RUN "$CF" scan "$A" --x t=0:1:21 --out "$T/line" --quiet > /dev/null
ok "[ -s $T/line/scan.png ] && [ \$(wc -l < $T/line/scan.csv) -eq 22 ]" "a 1-D scan writes 21 rows and scan.png"
# scan.nc in xarray and VTK: scan.csv's values, bit for bit (2-D, 1-D, an expression crease)
if [ -z "${CF_VALGRIND:-}" ]; then
  out=$($PY "$(dirname "$0")/check_netcdf.py" "$T/t1" "$T/line" "$T/w" 2>&1)
  ok "[ \$? -eq 0 ]" "scan.nc opens in xarray and VTK with scan.csv's values: $out"
fi
# the text chunks an older curvefold left (format 2, chunk-NNNNNNN.csv) go with the scan's own
mkdir -p "$T/old/chunks" && printf 'x' > "$T/old/chunks/chunk-0000000.csv"
$RUN "$CF" scan "$A" --x t=0:1:5 --out "$T/old" --quiet > /dev/null
ok "[ -s $T/old/scan.nc ] && [ ! -e $T/old/chunks ]" "a scan into a folder with old text chunks removes them with its own"
# a 2-D scan where nothing folds still gets its maps, without a warning (it once said "gnuplot
# missing or failed": the contours of an empty map failed)
out=$($RUN "$CF" scan "$A" --x crease.folded.kappa=0.2:0.9:12 --y crease.folded.tau=-1:1:8 --out "$T/nofold" --quiet 2>&1)
ok "[ -s $T/nofold/total.png ] && [ -s $T/nofold/left.png ] && ! printf '%s' \"\$out\" | grep -q warning" "a 2-D scan with no feasible point draws its maps without a warning"
# scan.csv: by default up to 100000 points; --no-csv, --csv, --no-plots, --keep-chunks
$RUN "$CF" scan "$A" --x t=0:2:100001 --out "$T/big" --quiet --no-plots > /dev/null
ok "[ -s $T/big/scan.nc ] && [ ! -e $T/big/scan.csv ] && [ ! -e $T/big/scan.png ]" "a scan of 100001 points writes scan.nc, no scan.csv; --no-plots no picture"
ok "$PY -c 'import json; d=json.load(open(\"$T/big/scan.json\")); assert d[\"files\"]==[\"scan.nc\"], d[\"files\"]'" "scan.json lists the files written"
$RUN "$CF" scan "$A" --x t=0:1:21 --out "$T/nocsv" --quiet --no-csv --keep-chunks > /dev/null
ok "[ -s $T/nocsv/scan.nc ] && [ ! -e $T/nocsv/scan.csv ] && [ -s $T/nocsv/scan.png ] && [ -s $T/nocsv/chunks/chunk-0000000.bin ]" "--no-csv writes no scan.csv; --keep-chunks keeps chunks/"
$RUN "$CF" scan "$A" --x t=0:1:21 --out "$T/nocsv" --quiet --csv --resume > /dev/null
ok "cmp -s $T/line/scan.csv $T/nocsv/scan.csv && cmp -s $T/line/scan.nc $T/nocsv/scan.nc" "--resume of a finished scan kept by --keep-chunks writes the same scan.csv (on --csv) and scan.nc"

# MPI: 1 and 2 ranks give identical files (when built with MPI and not under valgrind)
if [ -z "${CF_VALGRIND:-}" ] && "$CF" --version | grep -q '(scan across processes: mpi)' && command -v mpirun > /dev/null; then
  mpirun --allow-run-as-root --oversubscribe -np 2 "$CF" scan "$A" --x crease.folded.kappa=1:2:40 --y crease.folded.tau=-1:1:30 --threads 1 --out "$T/mpi" --quiet > "$T/mpi.log" 2>&1
  ok "grep -q 'on 2 process' $T/mpi.log" "mpirun -np 2 runs the scan on 2 processes ($(tail -c 300 $T/mpi.log))"
  ok "cmp -s $T/t1/scan.csv $T/mpi/scan.csv && cmp -s $T/t1/scan.json $T/mpi/scan.json && cmp -s $T/t1/scan.nc $T/mpi/scan.nc" "1 and 2 MPI ranks write identical files (scan.nc too)"
else
  echo "note: MPI part skipped (no MPI build, no mpirun, or under valgrind)"
fi

# SIGKILL mid-way, then --resume: the same files as an uninterrupted scan
args=(scan "$W" --x crease.folded.tau=-0.4:0.4:60 --y t=0.5:1:50 --threads 1 --chunk 100 --quiet)
"$CF" "${args[@]}" --out "$T/full" > /dev/null
$RUN "$CF" "${args[@]}" --out "$T/killed" > /dev/null &
pid=$!
for i in $(seq 1 600); do
  c=$(ls "$T/killed/chunks" 2> /dev/null | grep -c '^chunk-.*\.bin$')
  [ "$c" -ge 4 ] && break
  sleep 0.05
done
kill -9 $pid 2> /dev/null
wait $pid 2> /dev/null
ok "[ ! -e $T/killed/scan.csv ] && [ ! -e $T/killed/scan.nc ]" "a killed scan leaves no scan.csv or scan.nc that looks complete"
kept=$(ls "$T/killed/chunks" | grep -c '^chunk-.*\.bin$')
ok "[ $kept -ge 1 ] && [ $kept -lt 30 ]" "the killed scan left some finished chunks ($kept of 30)"
$RUN "$CF" "${args[@]}" --out "$T/killed" --resume --keep-chunks > /dev/null
ok "cmp -s $T/full/scan.csv $T/killed/scan.csv && cmp -s $T/full/scan.json $T/killed/scan.json && cmp -s $T/full/scan.nc $T/killed/scan.nc" "the resumed scan equals the uninterrupted one (scan.csv, scan.json, scan.nc)"
ok "[ -z \"\$(ls $T/killed | grep tmp)\" ]" "no temporary files are left after resuming"
out=$("$CF" scan "$W" --x crease.folded.tau=-0.3:0.4:60 --y t=0.5:1:50 --threads 1 --chunk 100 --quiet --out "$T/killed" --resume 2>&1)
rc=$?
ok "[ $rc -eq 2 ] && printf '%s' \"\$out\" | grep -q 'of another scan or damaged: its header is not this scan'" "resuming a different scan into the folder is refused (exit $rc)"

printf '%d passed, %d failed\n' "$pass" "$fail"
[ "$fail" -eq 0 ]
