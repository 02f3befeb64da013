#!/usr/bin/python3
"""The paper's figures that curvefold can make, from the problem files in problems/ (make gallery).

usage: gallery.py CURVEFOLD PROBLEMS_DIR OUT_DIR [--quick]

For each figure: the command that computes it (`curvefold shape`, `scan`, `path`), then a picture
of the folded shape in 3-D, shaded and coloured by the energy density (read from folded.vtp with
VTK's reader, drawn with matplotlib), or the command's own picture (landscapes, paths).  Writes
OUT_DIR/*.png and OUT_DIR/README.md, the page that shows each picture beside its figure and its
command, and lists the paper's figures not reproduced and why.  --quick: three figures at a coarse
mesh (the test's run)."""
import os
import shutil
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LightSource, Normalize
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
import vtk
from vtk.util.numpy_support import vtk_to_numpy as v2n

cli, pdir, out = sys.argv[1], sys.argv[2], sys.argv[3]
quick = "--quick" in sys.argv[4:]
os.makedirs(out, exist_ok=True)

# (name, paper figure, what, problem file, overrides, kind, extra CLI options)
FIGURES = [
    ("branch-a", "Fig. 2 (four_branches), Sec. 3", "a crease whose gamma varies along s: branch A of Theorem 3.1",
     "two-branches.yaml", [], "shape", []),
    ("branch-b", "Fig. 2 (four_branches), Sec. 3", "the same crease and sheet, branch B: the other surface through the crease",
     "two-branches.yaml", ["branch=B"], "shape", []),
    ("helical", "Sec. 4.1 (helical groups)", "a curved-crease Kresling pattern: two cylindrical tiles under a helical group",
     "helical.yaml", [], "shape", ["--ns", "32", "--nv", "4"]),
    ("translation", "Sec. 4.3 (translation groups)", "a periodic sheet: a cell of two cylindrical tiles, 5 x 2 copies",
     "translation.yaml", [], "shape", ["--ns", "32", "--nv", "4"]),
    ("rotation", "Sec. 4.4 (circle groups on both states)", "a disc of six cells about its centre",
     "rotation.yaml", [], "shape", ["--ns", "32", "--nv", "4"]),
    ("conformal", "Sec. 4.5 (conformal groups)", "a horn that grows like a shell: conical tiles under a similarity",
     "conformal.yaml", [], "shape", ["--ns", "32", "--nv", "4"]),
    ("miura-vertex", "Fig. four_fold, Sec. 5 (Theorem 5.1)", "a curved Miura vertex: four curved creases, cylindrical sectors",
     "miura-vertex.yaml", [], "shape", ["--ns", "32", "--nv", "4"]),
    ("miura-loops", "Sec. 5 (Algorithm 6)", "a Miura vertex whose rulings close into loops around it",
     "miura-loops.yaml", [], "shape", ["--ns", "32", "--nv", "4"]),
    ("miura-cell", "Fig. 4fold_helical, Sec. 5", "the loop vertex as the cell of a doubly periodic sheet under helical screws",
     "miura-cell.yaml", [], "shape", ["--ns", "16", "--nv", "4"]),
    ("landscape", "Fig. folding (b-c), Sec. 6.2", "the annulus's energy landscape over (kappa, tau): `scan`'s total.png",
     "annulus.yaml", [], "scan", ["--x", "crease.folded.kappa=1:3:201", "--y", "crease.folded.tau=-0.8:1.6:201"]),
    ("path", "Fig. folding (d-e), Sec. 6.2", "a least-energy folding path on the landscape, with the graph-search reference",
     "annulus.yaml", ["crease.folded.tau=0.8"], "path", ["--reference", "101", "--frames", "0"]),
    ("fan-snapshots", "Fig. snapshots (b), Sec. 6.2", "an open fan of five cells folding: alpha = 0.8, 1.2, 1.6 rad",
     "rotation-fan.yaml", [], "snapshots", ["structure.alpha", [0.8, 1.2, 1.6]]),
    ("buckled-cylinder", "Fig. buckling (a-b), Sec. 7", "a thin-walled cylinder buckled in diamonds: a circle group of order 8, stacked",
     "buckled-cylinder.yaml", [], "shape", ["--ns", "16", "--nv", "4"]),
    ("buckled-cone", "Fig. cone buckling, Sec. 7", "a thin conical shell folded in rings: conformal cells around the cone",
     "buckled-cone.yaml", [], "shape", ["--ns", "16", "--nv", "4"]),
    ("rotation-rings", "Fig. cone buckling, Sec. 7", "a cone of four rings of eight cells (circle groups with a dilatation)",
     "rotation-rings.yaml", [], "shape", ["--ns", "16", "--nv", "2"]),
    ("straight", "Fig. continuous_normal, Sec. 3", "planar regions (energy density 0) meeting at a straight crease segment "
     "between two curved parts, bounded by their last rulings",
     "straight.yaml", ["crease.s=[-1.5, 1.5]", "crease.reference.kappa0=1.5*max(abs(s) - 0.5, 0)^2",
                       "crease.folded.kappa=3*max(abs(s) - 0.5, 0)^2", "crease.folded.tau=0.75*max(abs(s) - 0.5, 0)^2",
                       "tiles.left.boundary={constant: {length: 0.5}}", "tiles.right.boundary={constant: {length: 0.5}}"],
     "shape", ["--ns", "48", "--nv", "8"]),
    ("general-case", "Fig. general_case, Sec. 3", "two incompatible flat sheets (first panel: each tile on its own "
     "sheet, the unit circle's and an arc of radius 2 bending the other way) joined at one folded crease, in its four "
     "branches",
     "two-sheets.yaml", [], "branches", ["A", "B", "AB", "BA"]),
]
NOT_REPRODUCED = [
    ("Figs. of the algorithms' schematics and formulas (Sec. 4-5)", "diagrams, not computed shapes"),
    ("Fig. buckling (c), Sec. 7", "the stored energy against shortening is `make buckling` (out/buckling/), not part of this "
     "page"),
    ("the photographs of buckled shells (Sec. 7)", "experiments, not computations"),
]
if quick:
    FIGURES = [FIGURES[0], FIGURES[2], FIGURES[9], FIGURES[-1]]
    for k, f in enumerate(FIGURES):
        if f[5] == "shape":
            FIGURES[k] = f[:6] + (["--ns", "16", "--nv", "2"],)
        if f[5] == "scan":
            FIGURES[k] = f[:6] + (["--x", "crease.folded.kappa=1:3:41", "--y", "crease.folded.tau=-0.8:1.6:41"],)


def run(args):
    p = subprocess.run([cli] + args, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("gallery: %s failed (exit %d): %s" % (" ".join(args), p.returncode, p.stderr.strip()))
    return p


def read_vtp(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    o = r.GetOutput()
    P = v2n(o.GetPoints().GetData())
    F = v2n(o.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    D = v2n(o.GetPointData().GetArray("energy_density"))
    return P, F, D


def draw(ax, P, F, D, norm):
    """the folded tiles: each triangle coloured by its mean energy density, shaded by a light"""
    tris = P[F]
    dens = D[F].mean(axis=1)
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    light = np.array([0.4, -0.5, 0.75])
    light /= np.linalg.norm(light)
    shade = 0.45 + 0.55 * np.abs(n @ light)  # both sides lit: a sheet has no inside
    rgb = plt.get_cmap("RdYlBu_r")(norm(dens))[:, :3] * shade[:, None]
    coll = Poly3DCollection(tris, facecolors=rgb, edgecolors="none", linewidths=0)
    ax.add_collection3d(coll)
    lo, hi = P.min(axis=0), P.max(axis=0)
    c, r = (lo + hi) / 2, (hi - lo).max() / 2
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.set_box_aspect((1, 1, 1))
    ax.set_axis_off()


def shape_picture(name, title, folders, labels=None, flat=None):
    """folded.vtp of each folder side by side; flat: a folder whose flat.vtp is drawn first (the sheets)"""
    import textwrap
    meshes = [read_vtp(os.path.join(f, "folded.vtp")) for f in folders]
    if flat:
        meshes = [read_vtp(os.path.join(flat, "flat.vtp"))] + meshes
        labels = ["the flat sheets"] + list(labels)
    dmax = max(np.percentile(m[2], 98) for m in meshes) or 1.0
    norm = Normalize(0, dmax, clip=True)
    n = len(meshes)
    fig = plt.figure(figsize=(6.0 * n + 1.2, 6.4))
    w = 6.0 / (6.0 * n + 1.2)
    for k, (P, F, D) in enumerate(meshes):
        ax = fig.add_axes([k * w, 0.0, w, 0.86], projection="3d")
        ax.view_init(elev=90 if flat and k == 0 else 28, azim=-90 if flat and k == 0 else -60)
        draw(ax, P, F, D, norm)
        if labels:
            ax.set_title(labels[k], fontsize=10, y=0.95)
    cax = fig.add_axes([n * w + 0.15 * (1 - n * w), 0.2, 0.2 * (1 - n * w), 0.55])
    sm = plt.cm.ScalarMappable(norm=norm, cmap="RdYlBu_r")
    fig.colorbar(sm, cax=cax, label="energy density (Em h^3/24) Lambda^2")
    fig.suptitle("\n".join(textwrap.wrap(title, 70 * n)), fontsize=11, y=0.98)
    fig.savefig(os.path.join(out, name + ".png"), dpi=90)
    plt.close(fig)


rows = []
with tempfile.TemporaryDirectory() as T:
    for name, fig, what, prob, sets, kind, extra in FIGURES:
        path = os.path.join(pdir, prob)
        setargs = [a for s in sets for a in ("--set", s)]
        folder = os.path.join(T, name)
        if kind == "shape":
            args = ["shape", path] + setargs + list(extra) + ["--out", folder]
            run(args)
            shape_picture(name, "%s: %s" % (prob, what), [folder])
        elif kind == "snapshots":
            key, values = extra
            folders, labels = [], []
            for k, v in enumerate(values):
                f = os.path.join(folder, str(k))
                run(["shape", path, "--set", "%s=%r" % (key, v), "--ns", "16" if quick else "32", "--nv", "4", "--out", f])
                folders.append(f)
                labels.append("%s = %g" % (key, v))
            args = ["shape", path, "--set", "%s=V" % key, "--out", "DIR", "(V = %s)" % ", ".join("%g" % v for v in values)]
            shape_picture(name, "%s: %s" % (prob, what), folders, labels)
        elif kind == "branches":
            folders = []
            for b in extra:
                f = os.path.join(folder, b)
                run(["shape", path, "--set", "branch=" + b, "--ns", "16" if quick else "48", "--nv", "4" if quick else "8",
                     "--out", f])
                folders.append(f)
            args = ["shape", path, "--set", "branch=X", "--out", "DIR", "(X = %s)" % ", ".join(extra)]
            shape_picture(name, "%s: %s" % (prob, what), folders, ["branch " + b for b in extra], flat=folders[0])
        elif kind == "scan":
            args = ["scan", path] + setargs + list(extra) + ["--quiet", "--no-csv", "--out", folder]
            run(args)
            shutil.copy(os.path.join(folder, "total.png"), os.path.join(out, name + ".png"))
        else:  # path
            args = ["path", path] + setargs + list(extra) + ["--out", folder]
            run(args)
            shutil.copy(os.path.join(folder, "landscape.png"), os.path.join(out, name + ".png"))
        shown = ["curvefold"] + [a.replace(pdir, "problems").replace(folder, "DIR") for a in args]
        # an override with spaces, braces or * is quoted as a shell needs it (not the snapshots' legend)
        shown = [("'%s'" % a) if kind not in ("snapshots", "branches") and any(c in a for c in " {}*()[]") else a for a in shown]
        rows.append((name, fig, what, " ".join(shown)))
        print("gallery: %s.png (%s)" % (name, fig))

with open(os.path.join(out, "README.md"), "w") as f:
    f.write("# Gallery: the paper's figures from curvefold\n\n")
    f.write("Every picture is computed from a problem file of `problems/` by the command beside it (`make gallery`\n"
            "writes them again; `examples/gallery.py`), the folded shapes drawn from `folded.vtp`, each triangle\n"
            "coloured by its energy density and shaded.  Figure numbers are those of Liu & James, \"Design of\n"
            "origami structures with curved tiles between the creases\".\n\n")
    for name, fig, what, cmd in rows:
        f.write("## %s\n\n%s.\n\n![%s](%s.png)\n\n```\n%s\n```\n\n" % (fig, what[0].upper() + what[1:], name, name, cmd))
    f.write("## Not reproduced\n\n| figure | why |\n|---|---|\n")
    for fig, why in NOT_REPRODUCED:
        f.write("| %s | %s |\n" % (fig, why))
print("gallery: %d pictures and %s" % (len(rows), os.path.join(out, "README.md")))
