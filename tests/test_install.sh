#!/bin/bash
# The installed library as a user meets it: `cmake --install` into a temporary prefix, then the
# example program (examples/energy_demo.c) built four ways against the installed tree (pkg-config
# shared and --static, find_package shared and static) must print the energies the CLI prints;
# the shared library has its SONAME and exports exactly the functions the public headers declare.
# usage: test_install.sh SOURCE_DIR BUILD_DIR
set -u
S=$1; B=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
P=$T/prefix
pass=0; fail=0
ok() { if eval "$1"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $2"; fi; }
cmake --install "$B" --prefix "$P" > "$T/install.log" 2>&1
ok "[ \$? -eq 0 ]" "cmake --install into a temporary prefix"
LIB=$(cd "$P" && ls -d lib* | head -1)
for f in "$LIB/libcurvefold.a" "$LIB/libcurvefold.so.0.1.0" "$LIB/libcurvefold.so.0" "$LIB/libcurvefold.so" \
         include/curvefold.h include/curvefold/energy.h include/curvefold/scan.h bin/curvefold \
         share/man/man1/curvefold.1 "$LIB/pkgconfig/curvefold.pc" "$LIB/cmake/curvefold/curvefoldConfig.cmake" \
         "$LIB/cmake/curvefold/curvefoldConfigVersion.cmake" "$LIB/cmake/curvefold/curvefoldTargets.cmake"; do
  ok "[ -e '$P/$f' ]" "installed: $f"
done
ok "readelf -d '$P/$LIB/libcurvefold.so.0.1.0' | grep -q 'SONAME.*libcurvefold.so.0'" "the shared library's SONAME is libcurvefold.so.0"
# exported: only cf_ functions, and exactly those the public headers declare
nm -D --defined-only "$P/$LIB/libcurvefold.so" | awk '$2 == "T" {print $3}' | sed 's/@.*//' | sort > "$T/exported"
grep -hoE '^[A-Za-z][A-Za-z0-9_ *]*[ *]cf_[A-Za-z0-9_]+ *\(' "$P"/include/curvefold/*.h | grep -oE 'cf_[A-Za-z0-9_]+ *\($' | tr -d ' (' | sort -u > "$T/declared"
ok "[ -s '$T/exported' ] && diff '$T/exported' '$T/declared' > '$T/symdiff'" "the .so exports exactly the declared functions ($(wc -l < "$T/exported") of them; $(head -c 300 "$T/symdiff" 2> /dev/null))"
ok "! grep -qE '^(cf_nlopt_minimize|cf_gpq_str|cf_scene_energy|cf_expr_alloc)$' '$T/exported'" "internal functions are not exported"
ok "[ -z \"\$(nm -D --defined-only '$P/$LIB/libcurvefold.so' | awk '\$2 ~ /[TDB]/ && \$3 !~ /^cf_/ {print \$3}')\" ]" "no symbol but cf_ ones is exported"
ok "man -l '$P/share/man/man1/curvefold.1' 2> /dev/null | grep -q 'EXIT STATUS' || grep -q '^.SH EXIT STATUS' '$P/share/man/man1/curvefold.1'" "the man page has the exit codes"
ok "'$P/bin/curvefold' --version | grep -q '^curvefold 0.1.0'" "the installed CLI runs"
# what the example must print: the CLI's energies of the same states
want=$("$P/bin/curvefold" energy "$S/problems/annulus.yaml" --set 'crease.folded.tau=0.3*t' --t 1 | grep -oE 'total [0-9.]+' | cut -c7-18)
check_run() { # check_run DESCRIPTION BINARY [ENV]
  local out
  out=$(cd "$T" && env ${3:-} "$2" "$S/problems/annulus.yaml" "$T/folded-$(basename "$2").vtp" 2>&1)
  ok "printf '%s' \"\$out\" | grep -q 't = 1.00  left 0.149718801748  right 0.083672717679  total ${want}'" "$1: the energy at t = 1 is the CLI's ($out)"
  ok "printf '%s' \"\$out\" | grep -q 'mesh: 2145 vertices, 4096 triangles'" "$1: the mesh"
  ok "[ -s '$T/folded-$(basename "$2").vtp' ]" "$1: folded.vtp written"
}
export PKG_CONFIG_PATH="$P/$LIB/pkgconfig"
ok "[ \"\$(pkg-config --modversion curvefold)\" = 0.1.0 ]" "pkg-config finds curvefold 0.1.0"
ok "cc -std=c11 -Wall -Wextra -Werror -O2 '$S/examples/energy_demo.c' \$(pkg-config --cflags --libs curvefold) -o '$T/demo_pc'" "the example builds through pkg-config (shared)"
ok "ldd '$T/demo_pc' | grep -q libcurvefold.so.0" "it links the shared library"
check_run "pkg-config, shared" "$T/demo_pc" "LD_LIBRARY_PATH=$P/$LIB"
STATIC_LIBS=$(pkg-config --static --libs curvefold | sed 's/-lcurvefold//')
ok "cc -std=c11 -Wall -Wextra -Werror -O2 '$S/examples/energy_demo.c' \$(pkg-config --cflags curvefold) '$P/$LIB/libcurvefold.a' $STATIC_LIBS -o '$T/demo_pcs'" "the example builds through pkg-config --static ($STATIC_LIBS)"
ok "! ldd '$T/demo_pcs' | grep -q libcurvefold" "it does not need the shared library"
check_run "pkg-config --static" "$T/demo_pcs"
for kind in shared static; do
  flag=OFF; [ $kind = static ] && flag=ON
  ok "cmake -S '$S/examples' -B '$T/cm-$kind' -DCMAKE_PREFIX_PATH='$P' -DUSE_STATIC=$flag > '$T/cm-$kind.log' 2>&1 && cmake --build '$T/cm-$kind' >> '$T/cm-$kind.log' 2>&1" "the example builds through find_package(curvefold), $kind ($(tail -3 "$T/cm-$kind.log" 2> /dev/null | tr '\n' ' '))"
  check_run "find_package, $kind" "$T/cm-$kind/energy_demo"
done
ok "ldd '$T/cm-shared/energy_demo' | grep -q libcurvefold.so.0 && ! ldd '$T/cm-static/energy_demo' | grep -q libcurvefold" "curvefold::curvefold is the shared library, curvefold::curvefold_static the static one"
printf '%d passed, %d failed\n' "$pass" "$fail"
[ "$fail" -eq 0 ]
