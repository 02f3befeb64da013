#!/bin/sh
# The Python package (python/curvefold) with pytest: values bit for bit those of the CLI.
# usage: test_python.sh SOURCE_DIR BUILD_DIR CURVEFOLD_CLI
set -eu
S=$1; B=$2
export CURVEFOLD_CLI=$3 CURVEFOLD_LIB=$B/libcurvefold.so.0 PROBLEMS=$S/problems PYTHONPATH=$S/python
cd "$B"
/usr/bin/python3 -m pytest -q -p no:cacheprovider "$S/python/tests"
# make python into a temporary site folder: a fresh python3 imports it with nothing set
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
make -s -C "$S" python BUILD="$B" PYDIR="$T" > /dev/null
out=$(env -u CURVEFOLD_LIB PYTHONPATH="$T" /usr/bin/python3 -c "import curvefold as cf; print(cf.library._name, cf.Problem('$S/problems/annulus.yaml').energy(t=1)['total'])")
echo "$out"
case "$out" in "$T/curvefold/libcurvefold.so.0 0.2157120184514502") echo "ok: make python installs a package a fresh python3 imports" ;;
  *) echo "FAIL: the installed package: $out"; exit 1 ;; esac
# examples/notebook.py as a script: the landscape, a path on it (its states' energies checked
# against the engine's inside), the folded shape; two pictures
MPLBACKEND=Agg /usr/bin/python3 "$S/examples/notebook.py" "$T/nb" > "$T/nb.log" 2>&1 || { cat "$T/nb.log"; echo "FAIL: examples/notebook.py"; exit 1; }
if [ -s "$T/nb/landscape.png" ] && [ -s "$T/nb/shape.png" ]; then echo "ok: examples/notebook.py draws the landscape, the path and the shape"; else echo "FAIL: examples/notebook.py wrote no pictures"; exit 1; fi
# the gallery (make gallery) on four figures at a coarse mesh (the four branches of two sheets among them): its pictures and its page
/usr/bin/python3 "$S/examples/gallery.py" "$CURVEFOLD_CLI" "$S/problems" "$T/gal" --quick > "$T/gal.log" 2>&1 || { cat "$T/gal.log"; echo "FAIL: examples/gallery.py"; exit 1; }
if [ -s "$T/gal/branch-a.png" ] && [ -s "$T/gal/helical.png" ] && [ -s "$T/gal/landscape.png" ] && [ -s "$T/gal/general-case.png" ] && grep -q '^## Not reproduced' "$T/gal/README.md" && grep -q 'curvefold shape problems/two-branches.yaml' "$T/gal/README.md"; then
  echo "ok: the gallery draws its figures and writes its page"
else echo "FAIL: the gallery's pictures or page"; exit 1; fi
