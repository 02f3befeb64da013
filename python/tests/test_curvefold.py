"""The Python package against the curvefold command: the same values bit for bit.
Run by tests/test_python.sh (make check) with CURVEFOLD_CLI, CURVEFOLD_LIB and PROBLEMS set."""
import csv
import json
import os
import subprocess
import threading
import time
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import curvefold as cf

CLI = os.environ["CURVEFOLD_CLI"]
PROBLEMS = os.environ["PROBLEMS"]
A = os.path.join(PROBLEMS, "annulus.yaml")
W = os.path.join(PROBLEMS, "wavy.yaml")


def cli(*args):
    r = subprocess.run([CLI, *args], capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


@pytest.mark.parametrize("path,sets,t", [(A, {}, None), (A, {"crease.folded.tau": 0.5}, 1.0), (W, {}, None),
                                         (os.path.join(PROBLEMS, "two-branches.yaml"), {}, 0.7)])
def test_energy_is_the_cli_json_bit_for_bit(path, sets, t):
    args = ["energy", path, "--json"] + sum((["--set", "%s=%r" % (k, v)] for k, v in sets.items()), [])
    if t is not None:
        args += ["--t", repr(t)]
    rc, out, err = cli(*args)
    assert rc == 0, err
    assert cf.Problem(path, set=sets).energy(t=t) == json.loads(out)


def test_energy_from_yaml_text_equals_the_file():
    text = open(A).read()
    assert cf.Problem(text=text).energy(t=0.8)["total"] == cf.Problem(A).energy(t=0.8)["total"]


def test_scan_arrays_are_the_cli_scan_bit_for_bit(tmp_path):
    axes = {"crease.folded.kappa": (1.0, 2.5, 31), "crease.folded.tau": (-1.0, 1.0, 17)}
    rc, out, err = cli("scan", A, "--x", "crease.folded.kappa=1:2.5:31", "--y", "crease.folded.tau=-1:1:17",
                       "--quiet", "--out", str(tmp_path / "s"))
    assert rc == 0, err
    g = cf.Problem(A).scan(axes, threads=2)
    assert g["E_total"].shape == (31, 17)
    rows = list(csv.DictReader(open(tmp_path / "s" / "scan.csv")))
    assert len(rows) == 31 * 17
    nbad = 0
    for i, row in enumerate(rows):
        ix, iy = i % 31, i // 31  # the first axis varies fastest
        assert float(row["crease.folded.kappa"]) == g["axes"]["crease.folded.kappa"][ix]
        assert float(row["crease.folded.tau"]) == g["axes"]["crease.folded.tau"][iy]
        assert row["status"] == g["status"][ix, iy]
        for k in ("E_left", "E_right", "E_total", "abserr"):
            if row[k] == "":
                assert np.isnan(g[k][ix, iy])
                nbad += 1
            else:
                assert float(row[k]) == g[k][ix, iy], (k, i)
    assert 0 < nbad < 4 * len(rows)  # the grid crosses the infeasible region: both kinds are compared


def test_shape_is_the_cli_mesh_bit_for_bit(tmp_path):
    rc, out, err = cli("shape", A, "--set", "crease.folded.tau=0.4", "--ns", "16", "--nv", "4", "--out",
                       str(tmp_path / "sh"))
    assert rc == 0, err
    m = cf.Problem(A, set={"crease.folded.tau": 0.4}).shape(ns=16, nv=4)
    piece = ET.parse(tmp_path / "sh" / "folded.vtp").getroot().find("PolyData/Piece")
    assert piece.get("NumberOfPoints") == str(17 * 9 + 17)  # the right tile's copies of the 17 crease points
    import vtk  # python3-vtk9, installed by the set-up: the binary file as ParaView reads it
    from vtk.util.numpy_support import vtk_to_numpy
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(str(tmp_path / "sh" / "folded.vtp"))
    r.Update()
    pts = vtk_to_numpy(r.GetOutput().GetPoints().GetData())
    assert pts.shape == m["vertices"].shape == (17 * 9 + 17, 3)
    assert np.array_equal(pts, m["vertices"])
    vn = vtk_to_numpy(r.GetOutput().GetPointData().GetArray("normal"))
    assert np.array_equal(vn, m["normals"])  # each tile's own normal at the crease, as in the VTK file
    assert np.array_equal(pts[17 * 9:], pts[:17])  # the copies sit on the crease points, bit for bit
    assert m["faces"].shape == (2 * 2 * 16 * 4, 3) and m["faces"].max() < len(pts)
    assert set(np.unique(m["tile"])) == {0, 1}
    assert np.allclose(np.linalg.norm(m["normals"], axis=1), 1.0, atol=1e-12)


def test_two_sheets_shape_has_each_tiles_own_flat_crease(tmp_path):
    """two sheets at one crease: the right tile's copies of the crease points are its own sheet's on
    the flat sheet (flat.vtp's reference points), the same points in space"""
    two = os.path.join(PROBLEMS, "two-sheets.yaml")
    rc, out, err = cli("shape", two, "--ns", "16", "--nv", "4", "--out", str(tmp_path / "ts"))
    assert rc == 0, err
    m = cf.Problem(two).shape(ns=16, nv=4)
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(str(tmp_path / "ts" / "flat.vtp"))
    r.Update()
    flat = vtk_to_numpy(r.GetOutput().GetPoints().GetData())[:, :2]
    assert np.array_equal(flat, m["flat"])
    left, right = m["flat"][:17], m["flat"][17 * 9:]  # the crease row, and the right tile's copies of it
    assert np.array_equal(left[0], right[0])  # both sheets start at x0(s1) = (1, 0)
    assert np.abs(left - right).max() > 0.1  # then apart: two sheets
    assert np.array_equal(m["vertices"][17 * 9:], m["vertices"][:17])  # one crease in space, bit for bit
    assert cf.Problem(two, set={"branch": "AB"}).energy()["branch"] == "AB"


def test_errors_carry_the_cli_exit_code_and_message():
    with pytest.raises(cf.InputError) as e:
        cf.Problem(A, set={"crease.folded.nope": 1})
    assert e.value.exit_code == 2 and 'unknown key "nope"' in str(e.value)
    with pytest.raises(cf.InputError) as e:
        cf.Problem(text="crease: [\n")
    assert "<text>:2:1: malformed YAML" in str(e.value)
    with pytest.raises(cf.NotAFoldError) as e:
        cf.Problem(A, set={"crease.folded.kappa": 0.5}).energy(t=1)
    rc, out, err = cli("energy", A, "--set", "crease.folded.kappa=0.5", "--t", "1")
    assert e.value.exit_code == rc == 3 and str(e.value) == err.strip()
    with pytest.raises(cf.InputError):
        cf.Problem(A).scan({"nokey": (0, 1, 3)})
    with pytest.raises(cf.InputError):
        cf.Problem(A).shape(ns=20000, nv=20000)


def test_a_scan_releases_the_gil():
    p = cf.Problem(A)
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.002)

    th = threading.Thread(target=tick)
    th.start()
    t0 = time.monotonic()
    p.scan({"crease.folded.kappa": (1.0, 3.0, 300), "crease.folded.tau": (-1.0, 1.0, 300)}, threads=1)
    t1 = time.monotonic()
    done.set()
    th.join()
    during = [x for x in ticks if t0 < x < t1]
    # the other thread ran while the scan computed (held, the GIL would give it no tick at all)
    assert t1 - t0 < 0.05 or len(during) >= 5, (t1 - t0, len(during))


def test_path_is_the_cli_path(tmp_path):
    rc, out, err = cli("path", A, "--set", "crease.folded.tau=0.8", "--objective", "integral", "--frames", "0", "--out",
                       str(tmp_path / "cli"))
    assert rc == 0, err
    want = json.load(open(tmp_path / "cli" / "path.json"))
    r = cf.Problem(A, set={"crease.folded.tau": 0.8}).path(objective="integral")
    assert r["verified"] is True
    for k in ("objective_value", "peak_energy", "integral", "images", "samples", "worst_margin_rulings",
              "worst_margin_kappa", "worst_margin_self", "initial_path", "algorithm"):
        assert r[k] == want[k], k
    assert r["evaluations"]["nlopt"] == want["evaluations"]["nlopt"]
    assert r["arrays"]["E_total"].shape == (want["samples"],)
    with pytest.raises(cf.InputError):
        cf.Problem(A).path(objective="fastest")


def test_structure_and_vertex_energies_are_the_cli_numbers():
    for f, t in (("translation.yaml", 0.5), ("rotation-cone.yaml", None), ("conformal.yaml", None),
                 ("helical.yaml", None), ("miura-vertex.yaml", 0.5), ("miura-loops.yaml", None), ("miura-cell.yaml", None)):
        path = os.path.join(os.path.dirname(A), f)
        rc, out, err = cli("energy", path, "--json", *(["--t", repr(t)] if t is not None else []))
        assert rc == 0, err
        want = json.loads(out)
        e = cf.Problem(path).energy(t=t)
        assert e["schema_version"] == 1 and e["total"] == want["total"] and e["abserr"] == want["abserr"], f
        assert [x["energy"] for x in e["tiles"]] == [x["energy"] for x in want["tiles"]], f
        assert e["method"] == want["method"], f
        if "structure" in want:
            assert e["structure"] == want["structure"] and e["checks"] == want["checks"] and e["tiles"] == want["tiles"], f
        else:
            assert [c["fold_angle"] for c in e["vertex"]["creases"]] == [c["fold_angle"] for c in want["vertex"]["creases"]]
        import jsonschema  # python3-jsonschema (make setup): the binding's JSON is of the documented kinds
        schema = json.load(open(os.path.join(os.path.dirname(A), "..", "docs", "schema", "curvefold.schema.json")))
        kind = "energy_structure" if "structure" in want else "energy_vertex"
        jsonschema.Draft202012Validator({"$defs": schema["$defs"], "$ref": "#/$defs/" + kind}).validate(e)
    tr = os.path.join(os.path.dirname(A), "translation.yaml")
    rc, out, err = cli("energy", tr, "--set", "structure.cell.s=[0, 1e9]")
    with pytest.raises(cf.NotAFoldError) as e:
        cf.Problem(tr, set={"structure.cell.s": [0, 1e9]}).energy()
    assert rc == e.value.exit_code == 3 and str(e.value) == err.strip()


def test_design_is_the_cli_design_with_the_same_options_by_name(tmp_path):
    two = os.path.join(os.path.dirname(A), "two-branches.yaml")
    rc, out, err = cli("design", two, "--target-branch", "B", "--model", "profile:8", "--out", str(tmp_path / "cli"))
    assert rc == 0, err
    want = json.load(open(tmp_path / "cli" / "design.json"))
    r = cf.Problem(two).design(target_branch="B", model="profile:8", out=str(tmp_path / "py"))
    for k in ("goal", "model", "goal_before", "goal_after", "tiles", "volume_after", "evaluations", "verified"):
        assert r[k] == want[k], k  # the same numbers, bit for bit (json reads %.17g back exactly)
    assert (tmp_path / "py" / "overrides.txt").read_text() == (tmp_path / "cli" / "overrides.txt").read_text()
    assert r["arrays"]["t"].shape[0] > 0
    # a structure's tiles, with two targets as a list
    rot = os.path.join(os.path.dirname(A), "rotation.yaml")
    rc, out, err = cli("design", rot, "--goal", "stiffness", "--target", "energy:left@0=1e-6", "--target",
                       "energy:right@0=2e-6", "--out", str(tmp_path / "cli2"))
    assert rc == 0, err
    want = json.load(open(tmp_path / "cli2" / "design.json"))
    r = cf.Problem(rot).design(goal="stiffness", target=["energy:left@0=1e-6", "energy:right@0=2e-6"])
    assert r["thickness"] == want["thickness"] and r["verified"] is True
    # the CLI's messages and exit codes
    with pytest.raises(cf.InputError) as e:
        cf.Problem(two).design(model="nope")
    assert e.value.exit_code == 2 and '--model is tile, profile[:N] or sheet[:P], got "nope"' in str(e.value)
    with pytest.raises(cf.InputError):
        cf.Problem(two).design(maxeval=1.5)  # a count is whole, never cut
    with pytest.raises(cf.InputError) as e:
        cf.Problem(two).design(colour="red")
    assert 'unknown design option "colour"' in str(e.value)
    rc, out, err = cli("design", A, "--goal", "stiffness", "--target", "energy@1=1e6", "--out", str(tmp_path / "bad"))
    with pytest.raises(cf.NotAFoldError) as e:
        cf.Problem(A).design(goal="stiffness", target="energy@1=1e6")
    assert rc == e.value.exit_code == 3 and str(e.value) == err.strip()


def test_a_closed_problem_and_states_that_do_not_fold_raise():
    p = cf.Problem(A)
    p.close()
    with pytest.raises(cf.Error):
        p.energy()
    rc, out, err = cli("shape", A, "--t", "1e300", "--out", "/tmp/curvefold-never-written")
    with pytest.raises(cf.NotAFoldError) as e:
        cf.Problem(A).shape(t=1e300)  # as shape --t 1e300: no mesh of a state that does not fold
    assert rc == e.value.exit_code == 3
    with pytest.raises(cf.InputError):
        cf.Problem(A).shape(t=float("nan"))
    with pytest.raises(cf.InputError):
        cf.Problem(A).scan({"t": (0, 1, 10 ** 9)})


def test_hostile_calls_raise_the_package_errors_never_abort_or_mislead(tmp_path):
    """found by a red-team helper: each of these aborted Python, ran something else than asked, or
    raised an exception that is not the package's"""
    # GSL's default handler aborted the process (the CLI exits 1)
    text = open(W).read() + "quadrature: {method: adaptive, max_panels: 1, rtol: 1e-15}\n"
    with pytest.raises(cf.InternalError) as e:
        cf.Problem(text=text).energy()
    assert "quadrature did not reach its tolerance" in str(e.value)
    # a negative or NaN start_t was taken as "not given": the path from the flat sheet
    with pytest.raises(cf.NotAFoldError):
        cf.Problem(A).path(images=4, start_t=-0.5)
    with pytest.raises(cf.InputError):
        cf.Problem(A).path(images=4, start_t=float("nan"))
    # a missing file: the CLI's exit code 2, not 1
    with pytest.raises(cf.InputError) as e:
        cf.Problem(str(tmp_path / "missing.yaml"))
    assert e.value.exit_code == 2
    # a NUL in the name opened the file named by its start
    with pytest.raises(cf.InputError):
        cf.Problem(A + "\0junk")
    # a non-finite t on a structure returned the file's energy
    with pytest.raises(cf.InputError):
        cf.Problem(os.path.join(PROBLEMS, "rotation.yaml")).energy(t=float("nan"))
    # a scan's bad counts and threads: the package's error, not NumPy's
    for axis in [(0, 0.1, -1), (0, 0.1, 2 ** 70), 0.1, (0, 0.1, float("nan")), (0, 0.1, float("inf")), (0, 0.1, None)]:
        with pytest.raises(cf.InputError):
            cf.Problem(A).scan({"crease.folded.tau": axis})
    with pytest.raises(cf.InputError):
        cf.Problem(A).scan({"crease.folded.tau": (0, 0.1, 3)}, threads=-5)
    with pytest.raises(cf.InputError):
        cf.Problem(A).design(maxeval=float("nan"))
    with pytest.raises(cf.InputError):
        cf.Problem(A).scan({"crease.folded.tau\0junk": (0, 0.1, 3)})
    with pytest.raises(cf.InputError):
        cf.Problem(A, set={"crease.folded.tau=0.9\0": 0.5})
    # any length-3 sequence is an axis, and whole floats count: as before the checks
    r = cf.Problem(A).scan({"crease.folded.tau": np.array([0, 0.1, 3])}, threads=np.int32(1))
    assert r["E_total"].shape == (3,)
    assert cf.Problem(A).scan({"crease.folded.tau": (0, 0.1, 3.0)}, threads=1.0)["E_total"].shape == (3,)
    # one design target: design.csv's columns as 1-d arrays (a 0-d array could not be indexed)
    r = cf.Problem(os.path.join(PROBLEMS, "translation.yaml")).design(out=str(tmp_path / "one"), goal="stiffness",
                                                                       target="energy:left@0=1e-6")
    assert r["arrays"]["t"].shape == (1,)
