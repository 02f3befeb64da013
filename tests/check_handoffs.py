#!/usr/bin/env python3
"""The 3-D hand-offs opened by the readers users open them in: for every problem of problems/,
`curvefold shape` into a temporary folder, then
  - VTK (python3-vtk9's vtkXMLPolyDataReader) reads folded.vtp and flat.vtp (binary, zlib), whose
    points and point data equal those of `shape --ascii` bit for bit, at least 3x smaller; every
    polygon's points are its own tile's (point_tile = its tile: each tile has its own copies of the
    crease vertices, at the same positions bit for bit), and every corner's point normal lies on
    the side of its polygon's normal (dot > 0, the shading of each tile up to the crease);
  - VTK's vtkOBJReader reads folded.obj: as many faces as folded.vtp has polygons (no tile
    dropped), every face of positive area (relative 1e-12), and every face-corner normal on the
    side of its face's normal (dot > 0: smooth shading does not bend across a crease);
  - shape.fold as JSON: the root frame is the flat crease pattern (2-D), every face
    counterclockwise on it, the folded form a child frame (3-D, foldedForm, parent 0), and every
    M/V edge's fold angle has the sign of its assignment (valley positive) and is nonzero, others 0;
  - pattern.svg (the cutting pattern) parses as XML, and its cut, mountain and valley lines are the
    FOLD file's B, M and V edges at 100 mm per unit length;
  - a folding motion (path --frames 5): motion.pvd parses, its 5 data sets in increasing time, each
    read by VTK;
  - the fold npm package (tests/check_fold.js, NODE_PATH) reads it: faces counterclockwise by its
    geometry, its filters' mountain and valley edges, neighbours sorted on the crease pattern, an
    ORIPA export with a line per edge.
Usage: check_handoffs.py CURVEFOLD PROBLEMS_DIR [NAMES...].  Exit 1 on the first kind of failure,
with every failure listed."""
import json, math, os, subprocess, sys, tempfile
import xml.etree.ElementTree as ET

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy as v2n

cli, pdir = sys.argv[1], sys.argv[2]
names = sys.argv[3:] or sorted(f for f in os.listdir(pdir) if f.endswith('.yaml'))
fails = []


def fail(msg):
    fails.append(msg)
    print('FAIL: ' + msg)


def read_vtp(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    if r.GetErrorCode() != 0:
        return None
    return r.GetOutput()


def cross(u, v):
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])



def check_fold(what, fold_path, svg_path):
    """A FOLD crease pattern and its cutting file (what: the problem and file named in failures);
    its vertices and edge assignments, or None."""
    with open(fold_path) as f:
        fold = json.load(f)
    vc = fold.get('vertices_coords', [])
    if 'creasePattern' not in fold.get('frame_classes', []) or any(len(x) != 2 for x in vc):
        fail('%s: the FOLD root frame is not the 2-D crease pattern' % what)
        return None
    cw = 0
    for face in fold['faces_vertices']:
        a, b, c = (vc[i] for i in face)
        if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) <= 0:
            cw += 1
    if cw:
        fail('%s: %d FOLD faces not counterclockwise on the crease pattern' % (what, cw))
    fr = fold.get('file_frames', [])
    if len(fr) != 1 or 'foldedForm' not in fr[0].get('frame_classes', []) or fr[0].get('frame_parent') != 0 \
            or not fr[0].get('frame_inherit') or len(fr[0]['vertices_coords']) != len(vc) \
            or any(len(x) != 3 for x in fr[0]['vertices_coords']):
        fail('%s: the FOLD folded form is not a 3-D child frame of the crease pattern' % what)
    ea, fa = fold['edges_assignment'], fold.get('edges_foldAngle')
    if fa is None or len(fa) != len(ea):
        fail('%s: no edges_foldAngle for every edge' % what)
        return None
    wrong = sum(1 for s, x in zip(ea, fa) if (s == 'V' and not x > 0) or (s == 'M' and not x < 0)
                or (s not in 'MV' and x != 0))
    if wrong:
        fail('%s: %d fold angles whose sign disagrees with their assignment' % (what, wrong))
    # the cutting pattern: an XML parser reads it; its cut, mountain and valley lines are FOLD's
    # B, M and V edges, at 100 mm per unit length (the default), y up, 5 mm margins
    svg = ET.parse(svg_path).getroot()
    ns = '{http://www.w3.org/2000/svg}'
    lo = [min(v[k] for v in vc) for k in range(2)]
    hi = [max(v[k] for v in vc) for k in range(2)]
    # the writer's own arithmetic and its 4 decimals (printf and Python round alike)
    to = lambda v: ('%.4f' % ((v[0] - lo[0]) * 100 + 5), '%.4f' % ((hi[1] - v[1]) * 100 + 5))
    for gid, letter in (('cut', 'B'), ('mountain', 'M'), ('valley', 'V')):
        g = svg.find('%sg[@id="%s"]' % (ns, gid))
        got = sorted(tuple(sorted([(l.get('x1'), l.get('y1')), (l.get('x2'), l.get('y2'))]))
                     for l in (g.findall(ns + 'line') if g is not None else []))
        want = sorted(tuple(sorted([to(vc[a]), to(vc[b])]))
                      for (a, b), s in zip(fold['edges_vertices'], fold['edges_assignment']) if s == letter)
        if got != want:
            fail('%s: %s\'s %s lines (%d) are not the FOLD %s edges (%d)' %
                 (what, os.path.basename(svg_path), gid, len(got), letter, len(want)))
    # the fold npm package (NODE_PATH: the set-up's node_modules)
    if os.environ.get('NODE_PATH'):
        q = subprocess.run(['node', os.path.join(os.path.dirname(os.path.abspath(__file__)), 'check_fold.js'),
                            fold_path], capture_output=True, text=True)
        if q.returncode != 0:
            fail('%s: the fold package: %s' % (what, (q.stdout + q.stderr).strip()))
    else:
        fail('NODE_PATH is not set: the fold npm package is not found')
    return vc, ea, fr[0]['vertices_coords'] if fr else []


for name in names:
    with tempfile.TemporaryDirectory() as out:
        p = subprocess.run([cli, 'shape', os.path.join(pdir, name), '--out', out], capture_output=True, text=True)
        if p.returncode != 0:
            fail('%s: shape exits %d: %s' % (name, p.returncode, p.stderr.strip()))
            continue
        folded = read_vtp(os.path.join(out, 'folded.vtp'))
        flat = read_vtp(os.path.join(out, 'flat.vtp'))
        if folded is None or flat is None or folded.GetNumberOfPolys() == 0:
            fail('%s: VTK cannot read folded.vtp / flat.vtp' % name)
            continue
        npoly = folded.GetNumberOfPolys()
        # each tile's own points: point_tile, normals on the side of their polygons
        P = v2n(folded.GetPoints().GetData())
        PN = v2n(folded.GetPointData().GetArray('normal'))
        PT = folded.GetPointData().GetArray('point_tile')
        CT = v2n(folded.GetCellData().GetArray('tile'))
        conn = v2n(folded.GetPolys().GetConnectivityArray()).reshape(-1, 3)
        if PT is None:
            fail('%s: folded.vtp has no point_tile array' % name)
        else:
            PT = v2n(PT)
            wrong_tile = int((PT[conn] != CT[:, None]).sum())
            if wrong_tile:
                fail('%s: %d polygon corners use a point of another tile (a shared crease vertex)' % (name, wrong_tile))
        fn = np.cross(P[conn[:, 1]] - P[conn[:, 0]], P[conn[:, 2]] - P[conn[:, 0]])
        against = int((np.einsum('ij,ikj->ik', fn, PN[conn]) <= 0).sum())
        if against:
            fail('%s: %d polygon corners of folded.vtp have a point normal against their polygon' % (name, against))
        # the copies of a crease vertex sit where the vertex does, bit for bit
        _, inv = np.unique(P, axis=0, return_inverse=True)
        tiles_at = {}
        for k, t in zip(inv.reshape(-1), PT if PT is not None else np.zeros(len(P), int)):
            tiles_at.setdefault(int(k), set()).add(int(t))
        shared = sum(1 for t in tiles_at.values() if len(t) > 1)
        if name in ('annulus.yaml', 'wavy.yaml', 'translation.yaml') and shared == 0:
            fail('%s: no crease point has a copy for each tile' % name)
        # the binary VTK against the ASCII one (--ascii): the same values, bit for bit, 3x smaller
        with tempfile.TemporaryDirectory() as out2:
            q = subprocess.run([cli, 'shape', os.path.join(pdir, name), '--ascii', '--out', out2],
                               capture_output=True, text=True)
            text = read_vtp(os.path.join(out2, 'folded.vtp')) if q.returncode == 0 else None
            if text is None:
                fail('%s: shape --ascii: VTK cannot read its folded.vtp' % name)
            else:
                same = v2n(text.GetPoints().GetData()).tobytes() == v2n(folded.GetPoints().GetData()).tobytes()
                pd, pt = folded.GetPointData(), text.GetPointData()
                for k in range(pt.GetNumberOfArrays()):
                    a = pt.GetArray(k)
                    b = pd.GetArray(a.GetName())
                    same = same and b is not None and v2n(a).tobytes() == v2n(b).tobytes()
                if not same:
                    fail('%s: the binary folded.vtp differs from the ASCII one' % name)
                ratio = os.path.getsize(os.path.join(out2, 'folded.vtp')) / os.path.getsize(os.path.join(out, 'folded.vtp'))
                if ratio < 3:
                    fail('%s: the binary folded.vtp is only %.2fx smaller than the ASCII one' % (name, ratio))
        # OBJ through VTK's reader (faces, normals)
        r = vtk.vtkOBJReader()
        r.SetFileName(os.path.join(out, 'folded.obj'))
        r.Update()
        obj = r.GetOutput()
        nface = obj.GetNumberOfPolys()
        if nface != npoly:
            fail('%s: folded.obj has %d faces, folded.vtp %d polygons' % (name, nface, npoly))
        normals = obj.GetPointData().GetNormals()
        pts = obj.GetPoints()
        cells = obj.GetPolys()
        cells.InitTraversal()
        ids = vtk.vtkIdList()
        bad_area = bad_normal = 0
        while cells.GetNextCell(ids):
            v = [pts.GetPoint(ids.GetId(k)) for k in range(3)]
            e1, e2 = sub(v[1], v[0]), sub(v[2], v[0])
            c = cross(e1, e2)
            area2 = math.sqrt(sum(x * x for x in c))
            scale = math.sqrt(sum(x * x for x in e1)) * math.sqrt(sum(x * x for x in e2))
            if not area2 > 1e-12 * scale:
                bad_area += 1
                continue
            if normals is None:
                continue
            for k in range(3):
                n = normals.GetTuple3(ids.GetId(k))
                if sum(n[i] * c[i] for i in range(3)) <= 0:
                    bad_normal += 1
        if normals is None:
            fail('%s: folded.obj has no normals' % name)
        if bad_area:
            fail('%s: folded.obj has %d faces of no area' % (name, bad_area))
        if bad_normal:
            fail('%s: folded.obj has %d face-corner normals against their face' % (name, bad_normal))
        # FOLD and the cutting pattern: one of each, or one per sheet (two sheets at one crease)
        if os.path.exists(os.path.join(out, 'shape.fold')):
            sheets = [('shape.fold', 'pattern.svg')]
        else:
            sheets = [('sheet-left.fold', 'pattern-left.svg'), ('sheet-right.fold', 'pattern-right.svg')]
        got = [check_fold('%s %s' % (name, f), os.path.join(out, f), os.path.join(out, g)) for f, g in sheets]
        if any(x is None for x in got):
            continue
        if len(got) == 2:
            # the sheets meet along one space curve: the folded points of the right sheet's crease
            # edge (its points on the left sheet's folded form) coincide with the left's to 1e-12
            left3 = np.array(got[0][2])
            right3 = np.array(got[1][2])
            d = np.min(np.linalg.norm(right3[:, None, :] - left3[None, :, :], axis=2), axis=1)
            common = int((d <= 1e-12 * max(1.0, np.abs(left3).max())).sum())
            if common < 3:
                fail('%s: the two sheets\' folded forms share %d points (the crease); expected its mesh points' % (name, common))
        vc = [v for x in got for v in x[0]]
        ea = [e for x in got for e in x[1]]
        print('%-22s %6d faces (OBJ = VTK), FOLD %d vertices, %d edges (%d M, %d V)' %
              (name, npoly, len(vc), len(ea), ea.count('M'), ea.count('V')))
# a folding motion (path --frames): motion.pvd is a VTK collection whose every data set VTK reads, in
# increasing time, each with each tile's own crease points (ParaView opens the .pvd itself; VTK's
# Python has no collection reader, so its XML is read here and each frame with VTK's reader)
if 'annulus.yaml' in names:
    with tempfile.TemporaryDirectory() as out:
        p = subprocess.run([cli, 'path', os.path.join(pdir, 'annulus.yaml'), '--fixed', '--frames', '5', '--out', out],
                           capture_output=True, text=True)
        try:
            col = ET.parse(os.path.join(out, 'motion.pvd')).getroot()
            sets = col.findall('Collection/DataSet')
        except (OSError, ET.ParseError) as e:
            sets = []
            fail('annulus.yaml path --frames 5: motion.pvd does not parse (%s; %s)' % (e, p.stderr.strip()))
        times = [float(d.get('timestep')) for d in sets]
        if len(sets) != 5 or times != sorted(times) or len(set(times)) != 5:
            fail('annulus.yaml: motion.pvd has %d data sets at %s; expected 5 in increasing time' % (len(sets), times))
        for d in sets:
            frame = read_vtp(os.path.join(out, d.get('file')))
            if frame is None or frame.GetNumberOfPolys() == 0 or frame.GetPointData().GetArray('point_tile') is None:
                fail('annulus.yaml: the motion frame %s does not read as VTK PolyData with point_tile' % d.get('file'))
# tiles of different thickness: each keeps its own up to the crease (no false gradient across it)
if 'annulus.yaml' in names:
    with tempfile.TemporaryDirectory() as out:
        p = subprocess.run([cli, 'shape', os.path.join(pdir, 'annulus.yaml'), '--set', 'tiles.left.thickness=0.01',
                            '--set', 'tiles.right.thickness=0.02', '--out', out], capture_output=True, text=True)
        d = read_vtp(os.path.join(out, 'folded.vtp')) if p.returncode == 0 else None
        if d is None:
            fail('annulus.yaml with two thicknesses: no folded.vtp (%s)' % p.stderr.strip())
        else:
            H = v2n(d.GetPointData().GetArray('thickness'))
            PT = v2n(d.GetPointData().GetArray('point_tile'))
            if set(H[PT == 0].tolist()) != {0.01} or set(H[PT == 1].tolist()) != {0.02}:
                fail('annulus.yaml with thicknesses 0.01 | 0.02: the tiles\' points hold %s | %s' %
                     (sorted(set(H[PT == 0].tolist())), sorted(set(H[PT == 1].tolist()))))
print('%d problems, %d failures' % (len(names), len(fails)))
sys.exit(1 if fails else 0)
