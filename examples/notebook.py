#!/usr/bin/python3
# %% [markdown]
# # curvefold from Python: the paper's landscape, a folding path on it, the folded shape
#
# The annulus of Liu & James (Sec. 6.2): a circular crease of curvature kappa0 = 1 folded to a
# helix of curvature kappa and torsion tau.  This file runs as a script
# (`python3 examples/notebook.py OUT`) and as a notebook (the `# %%` cells open in Jupyter or VS
# Code).  It needs the package (`make python`, or PYTHONPATH=python CURVEFOLD_LIB=build/libcurvefold.so.0),
# NumPy and matplotlib.  It writes OUT/landscape.png and OUT/shape.png (default out/notebook).

# %%
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files, no window (a notebook shows them inline anyway)
import matplotlib.pyplot as plt
import numpy as np

import curvefold as cf

here = os.path.dirname(os.path.abspath(__file__))
problem = os.path.join(here, "..", "problems", "annulus.yaml")
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "out", "notebook")
os.makedirs(out, exist_ok=True)

# %% [markdown]
# ## The energy landscape over (kappa, tau)
# Every point is the exact energy `curvefold scan` computes (the same bits); NaN where the state
# is no isometric fold (|kappa0| >= |kappa|, or the rulings cross).

# %%
p = cf.Problem(problem)
g = p.scan({"crease.folded.kappa": (1.0, 3.0, 201), "crease.folded.tau": (-0.8, 1.6, 201)}, threads=0)
kappa, tau = g["axes"]["crease.folded.kappa"], g["axes"]["crease.folded.tau"]
E = g["E_total"]  # shape (201, 201): [i, j] at kappa[i], tau[j]
feasible = np.isfinite(E)
print("landscape: %d of %d states fold; lowest E_total %.6g" % (feasible.sum(), E.size, np.nanmin(E)))

# %% [markdown]
# ## The least-energy folding path from the flat sheet to kappa = 2, tau = 0.8
# `path` optimises kappa(t), tau(t) under the non-intersection constraints and re-checks every
# state along the result.

# %%
r = cf.Problem(problem, set={"crease.folded.tau": 0.8}).path(objective="integral")
pk, pt, pE = r["arrays"]["kappa_c0"], r["arrays"]["tau_c0"], r["arrays"]["E_total"]
print("path: integral %.6g, peak %.6g, %d samples, verified %s" % (r["objective_value"], r["peak_energy"],
                                                                    r["samples"], r["verified"]))
# every state on the path is a state of the landscape: its energy is the engine's at that state
for k in (len(pk) // 3, 2 * len(pk) // 3):
    e = cf.Problem(problem, set={"crease.folded.kappa": float(pk[k]), "crease.folded.tau": float(pt[k])}).energy()
    assert e["total"] == pE[k], (k, e["total"], pE[k])

# %%
top = np.nanpercentile(E, 98)  # the colour scale ends below the blow-up where the rulings cross
fig, ax = plt.subplots(figsize=(8, 6))
im = ax.pcolormesh(kappa, tau, np.where(feasible, E, np.nan).T, shading="nearest", vmin=0, vmax=top,
                   cmap="RdYlBu_r")
ax.set_facecolor("0.6")  # grey: no fold
ax.contour(kappa, tau, np.where(feasible, E, np.nan).T, levels=np.linspace(top / 10, top, 10), colors="k",
           linewidths=0.5)
ax.plot(pk, pt, "k-", lw=2.5, label="least-energy path (integral)")
ax.plot(pk[[0, -1]], pt[[0, -1]], "ro", label="flat sheet, target")
ax.set_xlabel("kappa (1/length)")
ax.set_ylabel("tau (1/length)")
ax.set_title("annulus: E_total over (kappa, tau); grey: no isometric fold")
fig.colorbar(im, ax=ax, label="E_total (units of Em length^3)")
ax.legend(loc="lower right")
fig.savefig(os.path.join(out, "landscape.png"), dpi=110, bbox_inches="tight")

# %% [markdown]
# ## The folded shape at the target, in 3-D
# `shape` gives the mesh of `folded.vtp`: each tile has its own copies of the crease's points.

# %%
m = cf.Problem(problem, set={"crease.folded.tau": 0.8}).shape(ns=48, nv=12)
V, F, T = m["vertices"], m["faces"], m["tile"]
fig = plt.figure(figsize=(8, 6))
ax3 = fig.add_subplot(projection="3d")
for tile, colour in ((0, "#3f9fb5"), (1, "#f7c26b")):
    sel = F[T == tile]
    ax3.plot_trisurf(V[:, 0], V[:, 1], V[:, 2], triangles=sel, color=colour, edgecolor="none", shade=True,
                     label="left tile" if tile == 0 else "right tile")
ax3.set_box_aspect(np.ptp(V, axis=0))
ax3.set_title("the folded annulus at kappa = 2, tau = 0.8")
for axis in (ax3.xaxis, ax3.yaxis, ax3.zaxis):
    axis.set_major_locator(matplotlib.ticker.MaxNLocator(4))
fig.savefig(os.path.join(out, "shape.png"), dpi=110, bbox_inches="tight")
print("wrote %s/landscape.png and %s/shape.png" % (out, out))
