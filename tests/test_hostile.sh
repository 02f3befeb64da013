#!/bin/bash
# Hostile and careless input: each case asserts the exit code, the message's key words, and that
# nothing outside the case's --out folder changed (the sandbox is listed before and after; every
# injection string tries to create a file named PWNED*, which must never appear).
# usage: test_hostile.sh CURVEFOLD PROBLEMS_DIR
set -u
CF=$1
PROBLEMS=$2
RUN=""
if [ -n "${CF_VALGRIND:-}" ]; then
  RUN="valgrind -q --error-exitcode=99 --leak-check=full --show-possibly-lost=no --errors-for-leak-kinds=definite,indirect --suppressions=$(dirname "$0")/valgrind.supp"
fi
PY=/usr/bin/python3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
SB=$T/sandbox
mkdir -p "$SB"
cd "$SB" || exit 1
pass=0
fail=0
A=$PROBLEMS/annulus.yaml
W=$PROBLEMS/wavy.yaml
S=$PROBLEMS/translation.yaml
V=$PROBLEMS/miura-vertex.yaml

listing() { (cd "$SB" && find . -mindepth 1 | sort); }

# hcase CODE PATTERN OUT DESCRIPTION -- ARGS...: exit code, message (stdout+stderr) matching PATTERN,
# and every new or removed entry of the sandbox inside OUT (a path relative to the sandbox; - for none)
hcase() {
  local code=$1 pat=$2 out=$3 what=$4
  shift 5
  local changed rc msg bad=""
  listing > "$T/before"
  msg=$(timeout 120 $RUN "$CF" "$@" 2>&1)
  rc=$?
  listing > "$T/after"
  changed=$(diff "$T/before" "$T/after" | sed -n 's/^[<>] //p')
  if [ -n "$changed" ]; then
    if [ "$out" = "-" ]; then bad="changed: $changed"
    else
      while IFS= read -r e; do
        case "$e" in "./$out" | "./$out/"*) ;; *) bad="changed outside $out: $e" ;; esac
      done <<< "$changed"
    fi
  fi
  if [ -n "$(find "$T" / -maxdepth 1 -name 'PWNED*' 2>/dev/null)" ]; then bad="an injected command ran"; fi
  if [ "$rc" -eq "$code" ] && printf '%s' "$msg" | grep -qiE -- "$pat" && [ -z "$bad" ]; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    printf 'FAIL: %s (exit %s, want %s; %s; output: %s)\n' "$what" "$rc" "$code" "$bad" "$(printf '%s' "$msg" | head -c 400)"
  fi
  rm -f "$SB"/PWNED* /PWNED* 2>/dev/null
}

# ---------------------------------------------------------------- no shell through names
inj1="o/s';system('touch PWNED1');print '"
inj2="o/b\`touch PWNED2\`q"
inj3='o/d"; system("touch PWNED3"); print "'
inj4="o/@x'; x='system(\"touch PWNED4\")"
for s in "$inj1" "$inj2" "$inj3" "$inj4"; do
  hcase 0 'wrote .*shape.png' o "shape: an --out with gnuplot code runs nothing ($s)" -- shape "$A" --ns 8 --nv 2 --out "$s"
  rm -rf "$SB/o"
  hcase 0 'scan\.png|->' o "1-D scan: an --out with gnuplot code runs nothing ($s)" -- scan "$A" --x t=0:1:5 --quiet --out "$s"
  rm -rf "$SB/o"
  hcase 0 'total\.png|->' o "2-D scan: an --out with gnuplot code runs nothing ($s)" -- scan "$A" --x crease.folded.kappa=1:2:6 --y crease.folded.tau=-1:1:6 --quiet --out "$s"
  rm -rf "$SB/o"
  hcase 0 'landscape\.png' o "path: an --out with gnuplot code runs nothing ($s)" -- path "$A" --set crease.folded.tau=0.8 --images 4 --frames 2 --out "$s"
  rm -rf "$SB/o"
done
hcase 0 'design\.json' o "design: an --out with gnuplot code runs nothing" -- design "$PROBLEMS/two-branches.yaml" --target-branch B --out "$inj1"
rm -rf "$SB/o"
hcase 0 'path\.json' o "a structure's path: an --out with gnuplot code runs nothing" -- path "$S" --key structure.cell.tile1.length=0.8 --grid 11 --frames 2 --out "$inj1"
rm -rf "$SB/o"
hcase 0 'wrote .*shape.png' "it's" "a folder named with a quote still gets its picture" -- shape "$A" --ns 8 --nv 2 --out "it's"
if [ -s "$SB/it's/shape.png" ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: shape.png in a folder named with a quote"; fi
rm -rf "$SB/it's"
nl=$(printf 'o/a\nsystem("touch PWNED5")')
hcase 2 'control character' - "--out with a newline is refused (shape)" -- shape "$A" --out "$nl"
hcase 2 'control character' - "--out with a newline is refused (scan)" -- scan "$A" --x t=0:1:3 --out "$nl"
hcase 2 'control character' - "--out with a newline is refused (path)" -- path "$A" --out "$nl"
hcase 2 'control character' - "--out with a tab is refused" -- shape "$A" --out "$(printf 'a\tb')"
hcase 2 '\-\-out is empty' - "an empty --out is refused (shape), nothing written to /" -- shape "$A" --out ""
hcase 2 '\-\-out is empty' - "an empty --out is refused (scan)" -- scan "$A" --x t=0:1:3 --out ""
hcase 2 '\-\-out is empty' - "an empty --out is refused (path)" -- path "$A" --out ""
hcase 2 '\-\-out is empty' - "an empty --out is refused (design)" -- design "$A" --out ""
if [ -e /scan.csv ] || [ -e /scan.json ] || [ -e /flat.vtp ]; then fail=$((fail + 1)); echo "FAIL: files were written into /"; else pass=$((pass + 1)); fi

# ---------------------------------------------------------------- --set-file
printf 'crease.folded.tau=0.3\n' > "$T/f1.txt"
printf '# a comment\ncrease.folded.kappa=1.8\n' > "$T/f2.txt"
want=$("$CF" energy "$A" --set crease.folded.tau=0.3 --set crease.folded.kappa=1.8 2>&1 | grep -o 'total [0-9.e-]*')
hcase 0 "$want" - "two --set-file options both apply (no use of a freed buffer)" -- energy "$A" --set-file "$T/f1.txt" --set-file "$T/f2.txt"
hcase 0 "$want" - "--set-file then --set" -- energy "$A" --set-file "$T/f1.txt" --set crease.folded.kappa=1.8
hcase 2 'is a folder' - "--set-file of a folder is refused" -- energy "$A" --set-file "$T"
hcase 2 'cannot read --set-file' - "--set-file of a missing file" -- energy "$A" --set-file "$T/nope.txt"
hcase 2 'larger than 1 MiB|NUL byte' - "--set-file /dev/zero is refused before it fills the memory" -- energy "$A" --set-file /dev/zero
hcase 2 'larger than 1 MiB|NUL byte' - "--set-file /dev/urandom is refused" -- energy "$A" --set-file /dev/urandom
printf 'crease.folded.tau=0.3\0x\n' > "$T/nul.txt"
hcase 2 'NUL byte at byte 22' - "--set-file with a NUL byte names where" -- energy "$A" --set-file "$T/nul.txt"
printf 'crease.folded.tau\n' > "$T/noeq.txt"
hcase 2 'noeq.txt:1: .* is not KEY.PATH=VALUE' - "--set-file: a line without = names file and line" -- energy "$A" --set-file "$T/noeq.txt"
printf 'crease.folded.nope=1\n' > "$T/badkey.txt"
hcase 2 'unknown key "nope"' - "--set-file: an unknown key" -- energy "$A" --set-file "$T/badkey.txt"
for k in $(seq 1 17); do printf 'crease.folded.tau=0.%d\n' "$k" > "$T/s$k.txt"; done
args=(); for k in $(seq 1 17); do args+=(--set-file "$T/s$k.txt"); done
hcase 2 'too many --set-file' - "more than 16 --set-file options are refused" -- energy "$A" "${args[@]}"

# ---------------------------------------------------------------- sizes the user can ask for
for v in 0 -1 1025 70000 100000000 abc 1e3 ""; do
  hcase 2 '\-\-threads needs an integer in 1\.\.1024' - "--threads $v is refused" -- scan "$A" --x t=0:1:3 --threads "$v" --out sc
done
for v in 2001 100000000 -1; do
  hcase 2 '\-\-frames needs an integer in 0\.\.2000' - "--frames $v is refused" -- path "$A" --frames "$v" --out pa
done
for v in 0 1001 100000000; do
  hcase 2 '\-\-images needs an integer in 1\.\.1000' - "--images $v is refused" -- path "$A" --images "$v" --out pa
done
for v in 1 2 20; do
  hcase 2 '\-\-reference needs 0 \(no reference\) or a grid of 21\.\.4001' - "--reference $v is refused" -- path "$A" --reference "$v" --out pa
done
hcase 2 '\-\-reference needs an integer in 0\.\.4001' - "--reference 4002 is refused" -- path "$A" --reference 4002 --out pa
hcase 2 'mesh of 100000000 cells per tile' - "shape --ns 10000 --nv 10000 is refused before any work" -- shape "$A" --ns 10000 --nv 10000 --out sh
hcase 2 'mesh of 2000000 cells' - "shape --ns 2000 --nv 1000 is refused" -- shape "$A" --ns 2000 --nv 1000 --out sh
for v in 0 10001 -5 x; do
  hcase 2 '\-\-ns/\-\-nv need an integer in 1\.\.10000' - "shape --ns $v is refused" -- shape "$A" --ns "$v" --out sh
done
for v in 0 65 x; do
  hcase 2 '\-\-samples needs an integer in 1\.\.64' - "path --samples $v is refused" -- path "$A" --samples "$v" --out pa
done
for v in 0 17; do
  hcase 2 '\-\-modes-kappa needs an integer in 1\.\.16' - "path --modes-kappa $v is refused" -- path "$A" --modes-kappa "$v" --out pa
done
hcase 2 '\-\-grid needs an integer in 5\.\.2001' - "a structure path's --grid 2002 is refused" -- path "$S" --key structure.cell.tile1.length=0.8 --grid 2002 --out pa

# ---------------------------------------------------------------- problem files
$PY - "$T" <<'PYEOF'
import sys, os
T = sys.argv[1]
open(T + '/deep.yaml', 'w').write('crease: ' + '[' * 100000 + ']' * 100000 + '\n')
open(T + '/deepmap.yaml', 'w').write('crease:' + ''.join('\n' + '  ' * (k + 1) + 'a%d:' % k for k in range(200)) + ' 1\n')
open(T + '/wide.yaml', 'w').write('crease: [' + ', '.join(['1'] * 200001) + ']\n')
open(T + '/bomb.yaml', 'w').write('a: &a [1,1,1,1,1,1,1,1,1,1]\nb: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a,*a]\nc: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b]\n'
                                 'd: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c]\ne: &e [*d,*d,*d,*d,*d,*d,*d,*d,*d,*d]\nf: [*e,*e,*e,*e,*e,*e,*e,*e,*e,*e]\n')
PYEOF
ANN=$(cat "$A")
printf '%s\n---\ncrease: 1\n' "$ANN" > "$T/two.yaml"
printf '' > "$T/empty.yaml"
printf '# only a comment\n' > "$T/comment.yaml"
printf '42\n' > "$T/scalar.yaml"
printf -- '- a\n- b\n' > "$T/list.yaml"
printf 'crease: [\n' > "$T/open.yaml"
printf '\xff\xfe\x00garbage\n' > "$T/binary.yaml"
printf 'crease:\n\tfolded: 1\n' > "$T/tab.yaml"
printf 'foo: 1\n' > "$T/unknown.yaml"
printf '%s\n' "$ANN" | sed 's/kappa: .*/kappa: "2 *"/' > "$T/badexpr.yaml"
hcase 2 'too deeply nested' - "10^5 levels of nesting are refused while parsing" -- energy "$T/deep.yaml"
hcase 2 'too deeply nested' - "200 levels of nested mappings are refused" -- energy "$T/deepmap.yaml"
hcase 2 'too many values \(more than 100000\)' - "a list of 200001 values is refused as too large, not as too deep" -- energy "$T/wide.yaml"
hcase 2 'too many values' - "an alias bomb is refused" -- energy "$T/bomb.yaml"
hcase 2 'two.yaml:[0-9]+:1: a second YAML document' - "a second YAML document is refused, with its line" -- energy "$T/two.yaml"
hcase 2 'empty document' - "an empty file" -- energy "$T/empty.yaml"
hcase 2 'empty document' - "a file of comments" -- energy "$T/comment.yaml"
hcase 2 'a plain value; expected a mapping' - "a scalar document" -- energy "$T/scalar.yaml"
hcase 2 'a list; expected a mapping' - "a list document" -- energy "$T/list.yaml"
hcase 2 'open.yaml:2:1: malformed YAML' - "an unclosed bracket names line and column" -- energy "$T/open.yaml"
hcase 2 'expected a mapping|malformed' - "binary garbage" -- energy "$T/binary.yaml"
hcase 2 'tab.yaml:2:1: malformed YAML' - "a tab in the indentation" -- energy "$T/tab.yaml"
hcase 2 'missing key "crease"' - "a file without a crease" -- energy "$T/unknown.yaml"
hcase 2 'cannot open: No such file' - "a missing file" -- energy "$T/missing.yaml"
hcase 2 'cannot read the file' - "a folder as the problem file" -- energy "$T"
hcase 2 'badexpr.yaml:[0-9]+:[0-9]+: ' - "a bad expression names file, line and column" -- energy "$T/badexpr.yaml"
for cmd in energy shape check scan path design; do
  hcase 2 'missing the problem FILE|needs --out|usage' - "$cmd without a file" -- "$cmd"
done

# ---------------------------------------------------------------- command lines
hcase 2 'unknown command "bogus"' - "an unknown command" -- bogus "$A"
hcase 2 'usage: curvefold COMMAND' - "no command" --
hcase 2 'unknown option "--bogus"' - "an unknown option" -- energy "$A" --bogus
for v in "" abc nan inf -inf 1e400 0x; do
  hcase 2 '\-\-t needs a finite number' - "--t \"$v\" is refused" -- energy "$A" --t "$v"
done
hcase 2 '\-\-set needs KEY.PATH=VALUE' - "--set without =" -- energy "$A" --set foo
hcase 2 'unknown key "foo"' - "--set of an unknown key" -- energy "$A" --set foo.bar=1
hcase 2 'malformed value "\[1,"' - "--set with an unbalanced list" -- energy "$A" --set 'crease.folded.kappa=[1,'
hcase 2 'is not finite' - "--set of nan" -- energy "$A" --set crease.folded.kappa=nan
hcase 2 'is not finite|expected a finite number' - "--set of inf" -- energy "$A" --set crease.folded.kappa=inf
hcase 2 'axis "t=0:1:0": N must be an integer >= 1' - "a scan axis of 0 points" -- scan "$A" --x t=0:1:0 --out sc
hcase 2 'unknown key "nokey"' - "a scan over an unknown key" -- scan "$A" --x nokey=0:1:3 --out sc
hcase 2 'is not A:B:N' - "a scan axis without N" -- scan "$A" --x t=0:1 --out sc
hcase 2 '\-\-objective is barrier or integral' - "an unknown objective" -- path "$A" --objective nope --out pa
hcase 2 'unknown NLopt algorithm' - "an unknown algorithm" -- path "$A" --algorithm NOPE --out pa
hcase 2 '\-\-target-branch is A or B' - "an unknown branch" -- design "$A" --target-branch C --out de
hcase 2 'needs --out' - "shape without --out" -- shape "$A"
hcase 2 'needs --out' - "scan without --out" -- scan "$A" --x t=0:1:3

# ---------------------------------------------------------------- stored work: resume, lock, temporaries
SC=(scan "$A" --x crease.folded.kappa=1:2:20 --y crease.folded.tau=-1:1:20 --chunk 100 --quiet --keep-chunks)
fresh_scan() { rm -rf "$SB/st"; "$CF" "${SC[@]}" --out st > /dev/null 2>&1; }
# damage DESCRIPTION PATTERN PYTHON: damage chunk 1 (a binary chunk of 100 points: b, its bytes;
# H = 56 header bytes, S = 400 status bytes, then 8 doubles per point, a 24-byte footer; crc(b)
# re-signs b as the writer would), then resume
damage() {
  fresh_scan
  $PY - "$SB/st/chunks/chunk-0000001.bin" "$SB/st/chunks/chunk-0000002.bin" <<PYEOF
import sys, struct, zlib
p = sys.argv[1]
b = bytearray(open(p, 'rb').read())
other = open(sys.argv[2], 'rb').read()
H, S = 56, 400
def crc(b):
    b[-24 + 16:-24 + 20] = struct.pack('<I', zlib.crc32(bytes(b[:-24])))
    return b
$3
open(p, 'wb').write(bytes(b))
PYEOF
  hcase 2 "chunk .*chunk-0000001.bin of another scan or damaged: .*($2)" st "--resume refuses a chunk with $1" -- "${SC[@]}" --resume --out st
}
damage "a changed energy byte" "its footer is not the CRC-32" "b[H + S + 8 * 150] ^= 1"
damage "a changed status" "its footer is not the CRC-32" "b[H + 4 * 7] ^= 1"
damage "an unknown status, re-signed" "point 107 has no known status \(77\)" "b[H + 4 * 7:H + 4 * 8] = struct.pack('<i', 77); b = crc(b)"
damage "its last bytes cut off" "it has [0-9]+ bytes; expected 6880 for 100 points" "b = b[:5000]"
damage "bytes appended" "it has 6881 bytes; expected 6880" "b += b'x'"
damage "another scan's header" "its header is not this scan" "b[16] ^= 1; b = crc(b)"
damage "the next chunk's bytes" "its header is not this scan" "b = bytearray(other)"
damage "text in it" "it is not a curvefold chunk of format 3" "b = bytearray(b'status,E_left\n' * 500)"
damage "zeros of the right size" "it is not a curvefold chunk of format 3" "b = bytearray(len(b))"
damage "the footer's count changed, re-signed" "its footer is not the CRC-32" "b[-16:-8] = struct.pack('<q', 99)"
fresh_scan
hcase 0 'scanned 400 points' st "--resume of an intact scan passes" -- "${SC[@]}" --resume --out st
ok_same=$(cd "$SB/st" && md5sum scan.csv | cut -c1-32)
touch "$SB/st/chunks/chunk-0000002.bin.tmpAbC123" "$SB/st/scan.csv.tmpXyZ789" "$SB/st/scan.nc.tmpQwE456" "$SB/st/.total.png.tmp" "$SB/st/.plot-rgb-left.tmp"
hcase 0 'scanned 400 points' st "a resume after a kill removes the temporaries it left" -- "${SC[@]}" --resume --out st
if [ -z "$(find "$SB/st" -name '*.tmp*')" ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: temporaries survive a --resume: $(find "$SB/st" -name '*.tmp*')"; fi
if [ "$(cd "$SB/st" && md5sum scan.csv | cut -c1-32)" = "$ok_same" ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: the resumed scan.csv differs"; fi
# a second scan into a locked folder fails at once
if command -v flock > /dev/null; then
  fresh_scan
  flock "$SB/st/.curvefold.lock" sleep 5 &
  holder=$!
  sleep 0.5
  hcase 2 'another scan is writing into this folder' st "a second scan into a folder in use fails at once" -- "${SC[@]}" --out st
  kill $holder 2> /dev/null
  wait $holder 2> /dev/null
fi
# a killed rerun into a finished scan's folder leaves no old scan.csv beside the new chunks
fresh_scan
{ timeout -s KILL 1 "$CF" scan "$A" --x crease.folded.kappa=1:2:3000 --y crease.folded.tau=-1:1:3000 --threads 1 --chunk 2000 --quiet --out st > /dev/null 2>&1; } 2> /dev/null
# timeout -s KILL kills itself too, so the killed scan may still be exiting (an ASan process unmaps
# terabytes of shadow first): its lock goes when it is gone; wait for that, as a user's next run would
if command -v flock > /dev/null; then flock -w 20 "$SB/st/.curvefold.lock" true; else sleep 2; fi
if [ ! -e "$SB/st/scan.csv" ] && [ ! -e "$SB/st/scan.json" ] && [ ! -e "$SB/st/scan.nc" ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: a killed rerun left the old scan.csv/scan.json/scan.nc"; fi
hcase 2 'chunk .* is incomplete or damaged|another scan or damaged' st "resuming the killed rerun with other axes is refused" -- "${SC[@]}" --resume --out st
rm -rf "$SB/st"

# ---------------------------------------------------------------- a scan's identity, whole (found by review)
# an identity longer than 8 kB (a long --set) once was cut, and --resume took another scan's chunks
L=$($PY -c "print('0' + '+0' * 4200)")
"$CF" scan "$A" --set "crease.folded.tau=$L" --x crease.folded.kappa=1:2:30 --chunk 10 --no-plots --keep-chunks --quiet --out lid > /dev/null 2>&1
rm -f "$SB/lid/scan.json"
hcase 2 'another scan or damaged: its header is not this scan' lid "--resume with other axes after a long --set is refused (the identity is whole)" -- scan "$A" --set "crease.folded.tau=$L" --x crease.folded.kappa=3:4:30 --chunk 10 --no-plots --quiet --resume --out lid
rm -rf "$SB/lid"
# the problem is read once: from a pipe, the scan's identity and scan.nc hold the bytes it parsed
"$CF" scan <(cat "$A") --x crease.folded.kappa=1:2:30 --chunk 10 --no-plots --keep-chunks --quiet --out pipe > /dev/null 2>&1
rm -f "$SB/pipe/scan.json"
hcase 2 'another scan or damaged' pipe "--resume from a pipe with other file contents is refused" -- scan <(sed 's/thickness: 1.0/thickness: 2.0/' "$A") --x crease.folded.kappa=1:2:30 --chunk 10 --no-plots --quiet --resume --out pipe
rm -rf "$SB/pipe"
if command -v mkfifo > /dev/null; then
  mkfifo "$T/p.fifo"
  (cat "$A" > "$T/p.fifo" &)
  hcase 0 'scanned 5 points' ff "a scan of a problem from a FIFO reads it once and does not hang" -- scan "$T/p.fifo" --x crease.folded.kappa=1:2:5 --no-plots --quiet --out ff
  rm -rf "$SB/ff" "$T/p.fifo"
  # a chunk that is a FIFO is refused at once, not read forever
  "$CF" scan "$A" --x crease.folded.kappa=1:2:30 --chunk 10 --no-plots --keep-chunks --quiet --out cf > /dev/null 2>&1
  rm -f "$SB/cf/scan.json" "$SB/cf/chunks/chunk-0000001.bin"
  mkfifo "$SB/cf/chunks/chunk-0000001.bin"
  hcase 2 'chunk-0000001.bin of another scan or damaged: it is not a regular file' cf "--resume refuses a chunk that is a FIFO at once" -- scan "$A" --x crease.folded.kappa=1:2:30 --chunk 10 --no-plots --quiet --resume --out cf
  rm -rf "$SB/cf"
fi
# a text chunk of an older curvefold is named on --resume, not silently recomputed
mkdir -p "$SB/oldc/chunks" && printf '# curvefold-chunk 2\n' > "$SB/oldc/chunks/chunk-0000000.csv"
hcase 2 'chunk-0000000.csv of another scan or damaged: it is a text chunk of an older curvefold' oldc "--resume names an older curvefold's text chunk" -- scan "$A" --x t=0:1:5 --quiet --resume --out oldc
rm -rf "$SB/oldc"
# a chunk that cannot be written is named
mkdir -p "$SB/cw/chunks/chunk-0000000.bin/x"
hcase 1 'cannot write the chunk file .*chunk-0000000.bin' cw "a chunk that cannot be written is named" -- scan "$A" --x t=0:1:5 --quiet --out cw
rm -rf "$SB/cw"
# a picture's temporary name taken by a folder: the scan ends with a warning, nothing else touched
mkdir -p "$SB/pz/.plot-rgb-right.tmp"
hcase 0 'scanned 121 points' pz "a scan whose picture temporary is taken by a folder still finishes" -- scan "$A" --x crease.folded.kappa=1:2:11 --y crease.folded.tau=-1:1:11 --threads 1 --quiet --out pz
rm -rf "$SB/pz"
# a file name that is not UTF-8: the JSON still parses
cp "$A" "$SB/bad$(printf '\377').yaml"
out=$("$CF" energy "$SB/bad$(printf '\377').yaml" --json --set crease.folded.kappa=0.1 2> /dev/null)
if printf '%s' "$out" | $PY -c 'import json,sys; d=json.load(sys.stdin); assert d["error"]["file"].endswith("bad\u00ff.yaml")'; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: a non-UTF-8 file name breaks the JSON error: $out"; fi
rm -f "$SB/bad$(printf '\377').yaml"

# a file-size limit while scan.nc is written: exit 1 naming it, no temporary left (HDF5 once crashed at
# exit), and no picture of the failed scan left behind
out=$( (trap '' XFSZ; ulimit -f 200; "$CF" scan "$A" --x crease.folded.kappa=1:2:20000 --no-csv --quiet --out "$SB/fsz") 2>&1); rc=$?
if [ $rc -eq 1 ] && printf '%s' "$out" | grep -q 'cannot write .*scan.nc' && [ -z "$(find "$SB/fsz" -name '*.tmp*')" ] && [ ! -e "$SB/fsz/scan.nc" ] && [ ! -e "$SB/fsz/scan.png" ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: a file-size limit on scan.nc: exit $rc: $out"; fi
rm -rf "$SB/fsz"

# a file-size limit met by scan.csv, the signal not ignored by the shell: exit 1 naming it, no
# temporary (the process was killed by SIGXFSZ with its temporaries left: found by review); a
# limit scan.nc fits in is no refusal (the size was estimated 2x over)
out=$( (ulimit -f 800; "$CF" scan "$W" --x crease.folded.tau=-0.4:0.4:100 --y t=0.5:1:100 --no-plots --quiet --out "$SB/csvfsz") 2>&1); rc=$?
if [ $rc -eq 1 ] && printf '%s' "$out" | grep -q 'cannot write .*scan.csv' && [ -z "$(find "$SB/csvfsz" -name '*.tmp*')" ] && [ ! -e "$SB/csvfsz/scan.json" ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: a file-size limit on scan.csv: exit $rc: $out"; fi
out=$( (ulimit -f 75; "$CF" scan "$A" --x crease.folded.kappa=1:2:20 --y crease.folded.tau=-1:1:15 --no-csv --no-plots --quiet --out "$SB/ncfits") 2>&1); rc=$?
if [ $rc -eq 0 ] && [ -s "$SB/ncfits/scan.nc" ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: a file-size limit scan.nc fits in: exit $rc: $out"; fi
rm -rf "$SB/csvfsz" "$SB/ncfits"

# ---------------------------------------------------------------- a full disk
if [ "$(id -u)" -eq 0 ] && mkdir -p "$T/full" && mount -t tmpfs -o size=200k tmpfs "$T/full" 2> /dev/null; then
  hcase 1 'cannot write .*/full/p/.* \(input/output error\)' - "a path on a full disk names the file it could not write" -- path "$A" --set crease.folded.tau=0.8 --out "$T/full/p"
  if [ -z "$(find "$T/full" -type f -size 0)" ] && [ -z "$(find "$T/full" -name '*.tmp*')" ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: a full disk left empty or temporary files: $(find "$T/full" -type f -size 0 -o -name '*.tmp*')"; fi
  umount "$T/full"
else
  echo "note: not root or no tmpfs: the full-disk cases are not run"
fi

# ---------------------------------------------------------------- a scan row is what energy says
hcase 0 'scanned 3 points \(1 feasible\)' sl "a scanned crease length beyond 10000 is an invalid row, as energy refuses it" -- scan "$A" --x crease.s.1=1:30000:3 --quiet --out sl
if grep -q '^15000.5,invalid,' "$SB/sl/scan.csv"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: the long crease's row is not invalid"; fi
rm -rf "$SB/sl"
hcase 2 'interval \[0, 15000.5\] is 15000.5 long; expected at most 10000' - "energy refuses the same length" -- energy "$A" --set 'crease.s=[0, 15000.5]'
hcase 2 'empty expression' - "an expression of spaces is refused as empty, not read as 0" -- energy "$A" --set 'crease.folded.kappa="   "'
hcase 2 'empty expression' - "an empty expression is refused" -- energy "$A" --set 'crease.folded.kappa=""'
hcase 3 'not an isometric fold: flat state' - "gamma = pi/2 is no fold (exit 3), not an internal failure" -- energy "$PROBLEMS/two-branches.yaml" --set 'crease.reference={gamma: "pi/2"}'
hcase 2 'target 1: energy = -1 at t=0; expected a finite energy > 0' - "a structure design refuses a negative energy target, as a crease design does" -- design "$S" --goal stiffness --target energy@0=-1 --out de
hcase 2 'target 1: energy = -1 at t=1; expected a finite energy > 0' - "a crease design refuses a negative energy target" -- design "$A" --goal stiffness --target energy@1=-1 --out de

# ---------------------------------------------------------------- names gnuplot once misread (quotes doubled)
for s in "o/a''b" "'x" "o/''''" "o/x'''y" "o/@\`q\`"; do
  hcase 0 'wrote .*shape.png' "${s%%/*}" "shape: a folder named $s gets its picture and nothing outside it" -- shape "$A" --ns 8 --nv 2 --out "$s"
  if [ -s "$SB/$s/shape.png" ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: no shape.png in $s"; fi
  hcase 0 'scan.csv' "${s%%/*}" "scan: a folder named $s, nothing outside it" -- scan "$A" --x t=0.5:1.5:3 --quiet --out "$s"
  rm -rf "$SB/${s%%/*}"
done
long=$($PY -c "print('/'.join([\"x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x\"] * 50))")
printf 'keep' > "$SB/data.csv"
hcase 0 'path.csv' "x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x" "a 2.5 kB folder name of quotes cuts no script (no file outside --out is touched)" -- path "$A" --set crease.folded.tau=0.8 --images 4 --frames 0 --out "$long"
if [ "$(cat "$SB/data.csv")" = keep ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: data.csv was changed"; fi
rm -rf "$SB/x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x'x" "$SB/data.csv"
# overrides from --set-file live as long as the scan needs them (its identity, scan.json)
printf 'material.modulus=2\nmaterial.thickness=1\n' > "$T/sets.txt"
hcase 0 'scanned 3 points' sf "a scan with --set-file" -- scan "$A" --set-file "$T/sets.txt" --x t=0.5:1.5:3 --quiet --out sf
if grep -q '"overrides": \["material.modulus=2", "material.thickness=1"\]' "$SB/sf/scan.json"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: scan.json overrides: $(grep overrides "$SB/sf/scan.json")"; fi
hcase 0 'scanned 3 points' sf "--resume of a scan with --set-file is its own scan" -- scan "$A" --set-file "$T/sets.txt" --x t=0.5:1.5:3 --quiet --out sf --resume
rm -rf "$SB/sf"
# a chunk that claims other points, with a valid CRC: refused by its header, never read past the grid
"$CF" scan "$A" --x t=0.5:1.5:5 --chunk 2 --quiet --keep-chunks --out lr > /dev/null 2>&1
$PY - "$SB/lr/chunks/chunk-0000002.bin" <<'PYEOF'
import sys, struct, zlib
p = sys.argv[1]
b = bytearray(open(p, 'rb').read())
# chunk 2 holds point 4 only; claim 1000 points of it, with bytes and a CRC to match
b = b[:40] + struct.pack('<q', 1000) + b[48:56] + bytes(4000) + bytes(64 * 1000)
b += b'CFEND\0\0\0' + struct.pack('<q', 1000) + struct.pack('<I', zlib.crc32(bytes(b))) + bytes(4)
open(p, 'wb').write(bytes(b))
PYEOF
hcase 2 'chunk-0000002.bin of another scan or damaged: its header is not this scan' lr "a chunk that claims 1000 points of a 5-point scan, with its CRC, is refused" -- scan "$A" --x t=0.5:1.5:5 --chunk 2 --quiet --out lr --resume
rm -rf "$SB/lr"
mkdir -p "$SB/mixed"; printf 'x' > "$SB/mixed/scan.tmpl"; printf 'x' > "$SB/mixed/left.png"; printf 'x' > "$SB/mixed/.notes.tmp"
hcase 0 'scanned 3 points' mixed "a scan into a folder of other files leaves them alone" -- scan "$A" --x t=0.5:1.5:3 --quiet --out mixed
if [ -e "$SB/mixed/scan.tmpl" ] && [ -e "$SB/mixed/left.png" ] && [ -e "$SB/mixed/.notes.tmp" ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: a scan removed a user's file"; fi
rm -rf "$SB/mixed"

# ---------------------------------------------------------------- outputs over files
printf 'x' > "$SB/afile"
hcase 2 'cannot create the folder afile: Not a directory' afile "shape into a path that is a file fails and leaves the file" -- shape "$A" --out afile
if [ "$(cat "$SB/afile")" = "x" ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: the file given as --out was changed"; fi

printf '%d passed, %d failed\n' "$pass" "$fail"
[ "$fail" -eq 0 ]
