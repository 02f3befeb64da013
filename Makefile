# curvefold: the two commands of the README, and the set-up they share.
#   make demo   install what is missing, build, run the main job on problems/annulus.yaml
#   make check  install what is missing, build, run the whole test suite (ctest)
# Other targets: setup build install python bench accuracy buckling gallery check-sanitize check-valgrind check-release fuzz clean

PACKAGES := cmake make pkg-config gcc libc6-dev libgsl-dev libsundials-dev libmatheval-dev \
            libyaml-dev zlib1g-dev libnlopt-dev libnetcdf-dev libhdf5-dev libfreetype-dev fonts-dejavu-core gnuplot-nox valgrind clang libclang-rt-14-dev \
            libopenmpi-dev openmpi-bin libomp-dev bc python3 python3-numpy python3-pytest python3-vtk9 python3-xarray python3-netcdf4 python3-jsonschema python3-matplotlib python3-pil nodejs
BUILD    ?= build
JOBS     ?= 2
OUT      ?= out
PREFIX   ?= /usr/local

.PHONY: all setup build install python demo check bench accuracy buckling gallery check-sanitize check-valgrind check-release fuzz clean

all: build

setup:
	@missing=""; for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" -eq 0 ]; then \
	    echo "setup: installing$$missing"; \
	    apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $$missing; \
	  else \
	    echo "setup: missing packages; run as root:"; \
	    echo "  apt-get update && apt-get install -y --no-install-recommends$$missing"; exit 1; \
	  fi; \
	fi
	@# the fold npm package (the FOLD format's reference library): the hand-off tests read every
	@# shape.fold with it (tests/check_fold.js)
	@if [ ! -f .deps/node_modules/fold/package.json ]; then \
	  echo "setup: installing the fold npm package into .deps/"; \
	  npm install --prefix .deps --no-audit --no-fund --no-save --loglevel=error fold@0.12.0 || exit 1; \
	fi

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCF_WERROR=ON

build: setup $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j$(JOBS)

# the libraries (shared and static), headers, CLI, man page, curvefold.pc and the CMake package
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

# the Python package for the system python3 (import curvefold), with the shared library inside it
PYDIR ?= $(shell /usr/bin/python3 -c "import site; print(site.getsitepackages()[0])")
python: build
	@mkdir -p $(PYDIR)/curvefold
	cp python/curvefold/__init__.py $(PYDIR)/curvefold/
	cp $(BUILD)/libcurvefold.so.0 $(PYDIR)/curvefold/
	@echo "installed the curvefold package in $(PYDIR)/curvefold"

demo: build
	@mkdir -p $(OUT)
	@echo "== energy of the paper's annulus (problems/annulus.yaml, t = 1: kappa = 2, tau = 0)"
	$(BUILD)/curvefold energy problems/annulus.yaml
	@echo "== the same state with torsion (tau = 0.5)"
	$(BUILD)/curvefold energy problems/annulus.yaml --set crease.folded.tau=0.5
	@echo "== a crease whose curvature and torsion vary along s (problems/wavy.yaml)"
	$(BUILD)/curvefold energy problems/wavy.yaml
	@echo "== folded shape -> $(OUT)/annulus (ParaView: folded.vtp, Blender: folded.obj, FOLD: shape.fold)"
	$(BUILD)/curvefold shape problems/annulus.yaml --set crease.folded.tau=0.5 --out $(OUT)/annulus
	$(BUILD)/curvefold shape problems/wavy.yaml --out $(OUT)/wavy
	@echo "== the paper's energy landscape (Fig. fold_paths b-c): E_eff of each tile and of the sum over"
	@echo "   kappa in [1, 2] and tau in [-1, 1]; modulus 48/pi makes the energy equal E_eff -> $(OUT)/landscape"
	$(BUILD)/curvefold scan problems/annulus.yaml --x crease.folded.kappa=1:2:201 --y crease.folded.tau=-1:1:201 \
	  --set material.modulus=15.278874536821951 --out $(OUT)/landscape
	@echo "== the paper's two folding motions as 1-D scans over t -> $(OUT)/motion1, $(OUT)/motion2"
	$(BUILD)/curvefold scan problems/annulus.yaml --x t=0:1:101 --set material.modulus=15.278874536821951 --out $(OUT)/motion1
	$(BUILD)/curvefold scan problems/annulus.yaml --x t=0:1:101 --set material.modulus=15.278874536821951 \
	  --set 'crease.folded.tau=7*t^2*(t-1)^2' --out $(OUT)/motion2
	@echo "== the main job: the minimum-energy folding path from the flat sheet to kappa = 2, tau = 0.8,"
	@echo "   checked against the fast-marching reference -> $(OUT)/path (landscape.png, motion.pvd)"
	$(BUILD)/curvefold path problems/annulus.yaml --set crease.folded.tau=0.8 --objective integral \
	  --reference 401 --out $(OUT)/path
	@echo "== a path around an obstacle: the helix's crease would pass through itself near tau = 0, so the"
	@echo "   path from (4.5, 0.6) to (4.5, -0.6) goes around the slit's tip -> $(OUT)/obstacle (landscape.png)"
	$(BUILD)/curvefold path problems/helix-obstacle.yaml --start-t 0 --objective integral \
	  --kappa-range 3.4:5 --tau-range -0.75:0.75 --reference 401 --out $(OUT)/obstacle
	@echo "== thickness design: make problems/two-branches.yaml (gamma' != 0) prefer its dearer branch B along the"
	@echo "   folding, per tile and with an 8-term Bernstein profile h(s) -> $(OUT)/design, $(OUT)/design-profile"
	$(BUILD)/curvefold design problems/two-branches.yaml --target-branch B --out $(OUT)/design
	$(BUILD)/curvefold design problems/two-branches.yaml --target-branch B --model profile:8 --out $(OUT)/design-profile
	@echo "== a periodic structure (translation group, Algorithm 3): 5 x 2 cells of two cylindrical tiles -> $(OUT)/structure"
	$(BUILD)/curvefold energy problems/translation.yaml
	$(BUILD)/curvefold shape problems/translation.yaml --out $(OUT)/structure
	@echo "== a buckled cone (conformal group + 8 cells around, ring folds) -> $(OUT)/cone"
	$(BUILD)/curvefold energy problems/buckled-cone.yaml
	$(BUILD)/curvefold shape problems/buckled-cone.yaml --out $(OUT)/cone
	@echo "== a curved Miura vertex (four planar creases, the fourth solved so that P1 P2 P3 P4 = I) -> $(OUT)/miura"
	$(BUILD)/curvefold energy problems/miura-vertex.yaml
	$(BUILD)/curvefold shape problems/miura-vertex.yaml --out $(OUT)/miura
	@echo "== the vertex's least-energy path over a crease direction and the sheet's half-width, along the edge"
	@echo "   of the valid states -> $(OUT)/vpath (landscape.png, motion.pvd)"
	$(BUILD)/curvefold path problems/miura-vertex.yaml --key vertex.creases.1.direction=-0.45:0.45:-0.5:0.5 \
	  --key vertex.sheet.width=1.2:1.2:1.0:1.3 --objective integral --out $(OUT)/vpath
	@echo "== a curved Miura vertex whose rulings close into loops (Algorithm 6): four space-curve creases"
	@echo "   from a straight-crease tangent cone, tiles bending as general developables -> $(OUT)/loops,"
	@echo "   and its folding over the cone's fold angle -> $(OUT)/lpath"
	$(BUILD)/curvefold energy problems/miura-loops.yaml
	$(BUILD)/curvefold shape problems/miura-loops.yaml --out $(OUT)/loops
	$(BUILD)/curvefold path problems/miura-loops.yaml --key vertex.loops.fold=0.5:0.9 --out $(OUT)/lpath
	@echo "== a given flat sheet of four circular-arc creases folding over its fold angle, the energy it stores"
	@echo "   along the motion -> $(OUT)/sheet (energy.png, motion.pvd)"
	$(BUILD)/curvefold path problems/miura-sheet.yaml --key vertex.loops.fold=0.05:0.7 --out $(OUT)/sheet
	@echo "== that vertex as the unit cell of a doubly periodic sheet: the flat cells tile by translations, two"
	@echo "   commuting screws roll the folded ones up, smooth across the cells' sides -> $(OUT)/cell"
	$(BUILD)/curvefold energy problems/miura-cell.yaml
	$(BUILD)/curvefold shape problems/miura-cell.yaml --out $(OUT)/cell
	@echo "== the cell rolled up into a closed tube (close: g_A = g_B^2, by the fold and the bending) -> $(OUT)/tube"
	$(BUILD)/curvefold energy problems/miura-tube.yaml
	$(BUILD)/curvefold shape problems/miura-tube.yaml --out $(OUT)/tube
	@echo "== circle groups on the sheet and on the folded state (Algorithm 4): a pleated disc of six cells,"
	@echo "   and an open fan folding from flat over the rulings' folded angle -> $(OUT)/rotation, $(OUT)/fan"
	$(BUILD)/curvefold energy problems/rotation.yaml
	$(BUILD)/curvefold shape problems/rotation.yaml --out $(OUT)/rotation
	$(BUILD)/curvefold path problems/rotation-fan.yaml --key structure.alpha=0.55:1.8 --out $(OUT)/fan

check: build
	cd $(BUILD) && ctest --no-tests=error --output-on-failure -j$(JOBS)

bench: build
	$(BUILD)/bench/bench_energy
	$(BUILD)/bench/bench_scan problems $(BUILD)/curvefold
	PYTHONPATH=python CURVEFOLD_LIB=$(BUILD)/libcurvefold.so.0 /usr/bin/python3 bench/bench_python.py problems
	$(BUILD)/bench/bench_path
	$(BUILD)/bench/bench_obstacles 801 problems
	$(BUILD)/bench/bench_design
	$(BUILD)/bench/bench_structure problems
	bench/bench_scan_mpi.sh $(BUILD)/curvefold problems

# accuracy against speed for every method: out/accuracy/*.csv and *.png (docs/ACCURACY.md)
accuracy: build
	$(BUILD)/bench/bench_accuracy $(OUT)/accuracy

# the buckled cylinder's energy against shortening (paper Fig. "buckling"(c)): out/buckling/*.csv, *.png
buckling: build
	@mkdir -p $(OUT)
	$(BUILD)/bench/buckling $(OUT)/buckling

# the paper's figures that curvefold makes, from problems/, into docs/gallery/ (PNG and its page)
gallery: build
	/usr/bin/python3 examples/gallery.py $(BUILD)/curvefold problems docs/gallery

# ASan + UBSan build of everything, all tests
check-sanitize: setup
	cmake -S . -B $(BUILD)-asan -DCMAKE_BUILD_TYPE=Debug -DCF_SANITIZE=ON -DCF_WERROR=ON
	cmake --build $(BUILD)-asan -j$(JOBS)
	cd $(BUILD)-asan && ASAN_OPTIONS=detect_leaks=1 ctest --no-tests=error --output-on-failure -j$(JOBS)

# the fast tests under valgrind: any error or leak fails
check-valgrind: build
	cd $(BUILD) && CF_VALGRIND=1 ctest --no-tests=error --output-on-failure -L fast -j$(JOBS)

# the Release build (-O3, what a packager builds) with warnings as errors, and its fast tests
check-release: setup
	cmake -S . -B $(BUILD)-release -DCMAKE_BUILD_TYPE=Release -DCF_WERROR=ON
	cmake --build $(BUILD)-release -j$(JOBS)
	cd $(BUILD)-release && ctest --no-tests=error --output-on-failure -L fast -j$(JOBS)

# libFuzzer on the problem-file reader, the expression reader and the command line, FUZZ_SECONDS each
FUZZ_SECONDS ?= 60
fuzz: setup
	CC=clang cmake -S . -B $(BUILD)-fuzz -DCMAKE_BUILD_TYPE=Debug -DCF_FUZZ=ON
	cmake --build $(BUILD)-fuzz -j$(JOBS) --target fuzz_problem fuzz_expr fuzz_cli
	@mkdir -p $(BUILD)-fuzz/corpus-problem $(BUILD)-fuzz/corpus-expr $(BUILD)-fuzz/corpus-cli
	$(BUILD)-fuzz/tests/fuzz_problem -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	  $(BUILD)-fuzz/corpus-problem tests/fuzz/seeds-problem
	$(BUILD)-fuzz/tests/fuzz_expr -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	  $(BUILD)-fuzz/corpus-expr tests/fuzz/seeds-expr
	$(BUILD)-fuzz/tests/fuzz_cli -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 -close_fd_mask=3 \
	  $(BUILD)-fuzz/corpus-cli tests/fuzz/seeds-cli

clean:
	rm -rf $(BUILD) $(BUILD)-asan $(BUILD)-release $(BUILD)-fuzz $(OUT)
