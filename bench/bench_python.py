"""The Python package's cost over the C library's: the annulus on 1000 x 1000 points through
curvefold.Problem.scan (ctypes, NumPy arrays) against the same cf_scan_grid timed in C by
bench_scan.  usage: PYTHONPATH=python CURVEFOLD_LIB=build/libcurvefold.so.0 python3 bench/bench_python.py
[PROBLEMS]  (make bench runs it; never a timed test)."""
import os
import sys
import time

import curvefold as cf

problems = sys.argv[1] if len(sys.argv) > 1 else "problems"
p = cf.Problem(os.path.join(problems, "annulus.yaml"))
print("# scene grid threads seconds points_per_s (Python: curvefold.Problem.scan)")
for threads in (1, 2):
    t0 = time.monotonic()
    g = p.scan({"crease.folded.kappa": (1.0, 2.0, 1000), "crease.folded.tau": (-1.0, 1.0, 1000)}, threads=threads)
    t1 = time.monotonic()
    print("annulus  1000x1000 %d %8.3f %12.4g" % (threads, t1 - t0, 1e6 / (t1 - t0)))
