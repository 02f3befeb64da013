#!/bin/sh
# The layer check passes on the tree, and fails (exit 1, naming the violation) on an upward call,
# a cycle between two modules of one layer, and an upward include: fake modules are compiled into
# a temporary folder and handed to the check with --extra / --extra-source.
# usage: test_check_layers.sh SOURCE_DIR BUILD_DIR
set -u
S=$1; B=$2
PY=/usr/bin/python3
CHECK="$PY $S/tests/check_layers.py"
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
fails=0; n=0
ok() { n=$((n + 1)); echo "ok $n - $1"; }
no() { n=$((n + 1)); fails=$((fails + 1)); echo "not ok $n - $1"; }

if $CHECK "$S" "$B" > "$T/out" 2>&1; then ok "the tree's module graph is layered: $(cat "$T/out")"; else cat "$T/out"; no "the tree's module graph is layered"; fi
calls=$(sed -n 's/.* \([0-9]*\) calls between modules.*/\1/p' "$T/out")

# an upward call: a base module calling the scan (layer app)
printf 'void cf_scan_clear(void *);\nvoid cf_evil(void *r);\nvoid cf_evil(void *r) { cf_scan_clear(r); }\n' > "$T/evil.c"
cc -c "$T/evil.c" -o "$T/evil.o"
$CHECK "$S" "$B" --extra base/evil="$T/evil.o" > "$T/out" 2>&1; rc=$?
if [ $rc -eq 1 ] && grep -q "upward call: base/evil (layer base) uses cf_scan_clear of app/scan (layer app)" "$T/out"; then
  ok "an upward call (base -> app) fails with exit 1 and names the call"
else cat "$T/out"; no "an upward call fails (exit $rc)"; fi

# a cycle inside one layer: core/fa calls core/fb, which calls core/fa
printf 'int cf_fake_b(int);\nint cf_fake_a(int);\nint cf_fake_a(int x) { return x ? cf_fake_b(x - 1) : 0; }\n' > "$T/fa.c"
printf 'int cf_fake_a(int);\nint cf_fake_b(int);\nint cf_fake_b(int x) { return x ? cf_fake_a(x - 1) : 1; }\n' > "$T/fb.c"
cc -c "$T/fa.c" -o "$T/fa.o" && cc -c "$T/fb.c" -o "$T/fb.o"
$CHECK "$S" "$B" --extra core/fa="$T/fa.o" --extra core/fb="$T/fb.o" > "$T/out" 2>&1; rc=$?
if [ $rc -eq 1 ] && grep -q "cycle: core/fa -> core/fb -> core/fa" "$T/out"; then
  ok "a cycle between two modules of one layer fails with exit 1 and names it"
else cat "$T/out"; no "a cycle fails (exit $rc)"; fi

# an upward include: a core source including the app layer's header and a public app header
printf '#include "app/app.h"\n#include "curvefold/path.h"\n' > "$T/inc.c"
$CHECK "$S" "$B" --extra-source core/inc.c="$T/inc.c" > "$T/out" 2>&1; rc=$?
if [ $rc -eq 1 ] && grep -q 'src/core/inc.c:1: upward include of "app/app.h" (layer app) from layer core' "$T/out" &&
   grep -q 'src/core/inc.c:2: upward include of "curvefold/path.h" (layer app) from layer core' "$T/out"; then
  ok "upward includes (an internal and a public header) fail with exit 1 and name file and line"
else cat "$T/out"; no "an upward include fails (exit $rc)"; fi

# a call within the rules (core -> base) passes
printf 'const char *cf_strerror(int);\nconst char *cf_fine(void);\nconst char *cf_fine(void) { return cf_strerror(0); }\n' > "$T/fine.c"
cc -c "$T/fine.c" -o "$T/fine.o"
if $CHECK "$S" "$B" --extra core/fine="$T/fine.o" > "$T/out" 2>&1 && grep -q " $((calls + 1)) calls between modules" "$T/out"; then
  ok "a downward call (core -> base) is counted as a call and passes"
else cat "$T/out"; no "a downward call passes"; fi

echo "1..$n"
[ $fails -eq 0 ]
