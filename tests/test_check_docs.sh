#!/bin/sh
# The docs check passes on the tree, and fails on a link to a missing page, a page the README does
# not reach, a missing heading, and a reference to the material outside the repository (a copy of the docs in a temporary
# folder, damaged one way at a time).  usage: test_check_docs.sh SOURCE_DIR
set -u
S=$1; PY=/usr/bin/python3; CHECK="$PY $S/tests/check_docs.py"
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
n=0; fails=0
ok() { n=$((n + 1)); echo "ok $n - $1"; }
no() { n=$((n + 1)); fails=$((fails + 1)); echo "not ok $n - $1"; }
if $CHECK "$S" > "$T/out" 2>&1; then ok "the docs' links resolve: $(cat "$T/out")"; else cat "$T/out"; no "the docs' links resolve"; fi
fresh() { rm -rf "$T/r"; mkdir -p "$T/r"; cp "$S/README.md" "$T/r/"; cp -r "$S/docs" "$T/r/docs"; }
fresh; echo "see [the missing page](docs/NOPE.md)" >> "$T/r/README.md"
$CHECK "$T/r" > "$T/out" 2>&1 && no "a missing page fails" || { grep -q "missing file docs/NOPE.md" "$T/out" && ok "a link to a missing page fails, naming it" || no "a missing page is named"; }
fresh; echo "# Orphan" > "$T/r/docs/ORPHAN.md"
$CHECK "$T/r" > "$T/out" 2>&1 && no "an orphan page fails" || { grep -q "docs/ORPHAN.md: not reachable" "$T/out" && ok "a page the README does not reach fails" || no "an orphan is named"; }
fresh; echo "[x](docs/THEORY.md#no-such-heading)" >> "$T/r/README.md"
$CHECK "$T/r" > "$T/out" 2>&1 && no "a missing heading fails" || { grep -q "no heading #no-such-heading" "$T/out" && ok "a link to a missing heading fails" || no "a missing heading is named"; }
out=sha; out="${out}red" # in pieces: this file must not hold the reference it plants
fresh; mkdir -p "$T/r/src"; echo "/* see ../$out/THEORY.md */" > "$T/r/src/x.c"
$CHECK "$T/r" > "$T/out" 2>&1 && no "a reference outside the repository fails" || { grep -q "src/x.c: forbidden reference" "$T/out" && ok "a reference to the material outside the repository, in a source file, fails" || no "the reference is named"; }
echo "1..$n"
[ $fails -eq 0 ]
