from medial_cad.cli import main


def test_demo_in_process(tmp_path, capsys):
    assert main(["demo", "-o", str(tmp_path / "out")]) == 0
    assert (tmp_path / "out" / "medial_axis.png").exists()
    out = capsys.readouterr().out
    for name in ("decomposition.png", "two_element_aerofoil_blocks.step", "two_element_aerofoil.vtu",
                 "report.json"):
        assert (tmp_path / "out" / name).stat().st_size > 0
        assert f"wrote {tmp_path / 'out' / name}" in out
    import json

    (face,) = json.loads((tmp_path / "out" / "report.json").read_text())["faces"]
    assert face["euler_characteristic"] == -1 and face["index_theorem_holds"]
    meshio = pytest.importorskip("meshio")
    back = meshio.read(tmp_path / "out" / "two_element_aerofoil.vtu")
    assert len(back.get_cells_type("quad")) == face["mesh"]["quads"] > 0
    assert face["mesh"]["conforming"] and face["timings_ms"]["mesh"] > 0


def test_bad_options_exit_2(tmp_path, capsys):
    assert main(["frobnicate"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("medial-cad: error:")
    assert main([]) == 2


def test_unwritable_output_exit_2(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["demo", "-o", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "cannot create output folder" in err


# -- partition / info (issue 6) ------------------------------------------------

import json  # noqa: E402
import os  # noqa: E402

import pytest  # noqa: E402


def _cad():
    pytest.importorskip("OCP")
    from medial_cad.cad.build import as_occ_face
    from medial_cad.cad.step import read_step, shape_faces, write_step

    return as_occ_face, read_step, shape_faces, write_step


@pytest.fixture(scope="module")
def paper_step(tmp_path_factory):
    """The paper's faces side by side in one STEP file."""
    as_occ_face, _, _, write_step = _cad()
    from medial_cad.core import shapes
    from tests.cad.test_step import compound, moved

    faces = [moved(as_occ_face(s), dx=600 * (i % 4), dy=400 * (i // 4)) for i, s in enumerate(shapes.paper_set())]
    path = tmp_path_factory.mktemp("cli") / "paper.step"
    write_step(compound(faces), path)
    return path, faces


@pytest.fixture(scope="module")
def paper_run(paper_step, tmp_path_factory):
    path, _ = paper_step
    out = tmp_path_factory.mktemp("cli_out")
    args = ["partition", str(path), "-o", str(out / "blocks.step"), "--plot", str(out / "blocks.png"),
            "--report", str(out / "report.json")]
    return main(args), out


def test_partition_paper_faces_round_trip(paper_step, paper_run, capsys):
    from tests.cad.occ_checks import assert_tiles

    _, read_step, shape_faces, _ = _cad()
    _, faces = paper_step
    code, out = paper_run
    assert code == 0
    assert (out / "blocks.png").stat().st_size > 10_000
    report = json.loads((out / "report.json").read_text())
    back, names = read_step(out / "blocks.step", with_names=True)
    back_faces = shape_faces(back)
    assert len(report["faces"]) == len(faces)
    assert len(back_faces) == sum(len(f["blocks"]) for f in report["faces"])
    for entry, face in zip(report["faces"], faces):
        i = entry["index"]
        mine = [g for g, n in zip(back_faces, names) if n.startswith(f"face{i}_block")]
        assert len(mine) == len(entry["blocks"]) > 0
        from medial_cad import Frame

        frame = Frame(**{k: tuple(v) for k, v in entry["frame"].items()})
        assert_tiles(mine, face, frame)
        assert sum(b["area"] for b in entry["blocks"]) == pytest.approx(entry["area"], rel=1e-9)
        assert entry["index_theorem_holds"] == (entry["index_sum"] == entry["expected_index_sum"])
        assert entry["index_sum"] == sum(s["k"] for s in entry["singularities"])
        expected = sum(2 - c["n_c"] for c in entry["corners"]) - 4 * entry["euler_characteristic"]
        assert entry["expected_index_sum"] == expected
        assert entry["valid"] == (not entry["problems"])
        assert set(entry["timings_ms"]) == {"boundary", "medial_axis", "singularities", "decomposition", "mesh",
                                            "writeback"}
        assert all(entry["timings_ms"][k] >= 0 for k in entry["timings_ms"] if k != "mesh")


def test_partition_solid_in_place(paper_step, tmp_path, capsys):
    _, read_step, shape_faces, write_step = _cad()
    from OCP.TopAbs import TopAbs_SOLID

    from tests.cad.occ_checks import area, sub_shapes, valid, volume
    from tests.cad.test_step import plate_solid

    src, out = tmp_path / "plate.step", tmp_path / "plate_blocks.step"
    solid = plate_solid()
    write_step(solid, src)
    faces = shape_faces(read_step(src))
    top = max(range(len(faces)), key=lambda i: area(faces[i])) + 1
    assert main(["partition", str(src), "-o", str(out), "--face", str(top)]) == 0
    new = read_step(out)
    assert len(sub_shapes(new, TopAbs_SOLID)) == 1 and valid(new)
    assert volume(new) == pytest.approx(volume(solid), rel=1e-9)
    assert len(shape_faces(new)) > len(faces)
    assert f"face {top}:" in capsys.readouterr().out


def test_four_sided_output_meshes_transfinite_in_gmsh(tmp_path):
    as_occ_face, _, _, write_step = _cad()
    gmsh = pytest.importorskip("gmsh")
    from medial_cad.core import shapes
    from tests.cad.test_step import compound, moved

    chosen = [shapes.regular_polygon(6), shapes.regular_polygon(3), shapes.regular_polygon(5),
              shapes.rectangle()]
    src, out = tmp_path / "polys.step", tmp_path / "quads.step"
    write_step(compound([moved(as_occ_face(s), dy=150 * i) for i, s in enumerate(chosen)]), src)
    assert main(["partition", str(src), "-o", str(out), "--four-sided"]) == 0
    gmsh.initialize(["-noenv"], readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.occ.importShapes(str(out))
        gmsh.model.occ.synchronize()
        surfaces = gmsh.model.getEntities(2)
        assert len(surfaces) == 6 + 3 + 5 + 1
        for _, curve in gmsh.model.getEntities(1):
            gmsh.model.mesh.setTransfiniteCurve(curve, 6)
        for _, s in surfaces:
            gmsh.model.mesh.setTransfiniteSurface(s)
            gmsh.model.mesh.setRecombine(2, s)
        gmsh.model.mesh.generate(2)
        counts = {}
        for _, s in surfaces:
            kinds, tags, _ = gmsh.model.mesh.getElements(2, s)
            for k, t in zip(kinds, tags):
                counts[int(k)] = counts.get(int(k), 0) + len(t)
    finally:
        gmsh.finalize()
    assert counts == {3: 25 * len(surfaces)}  # quads only (type 3), 5 x 5 per face


def _listing(folder):
    return sorted(os.listdir(folder))


def test_bad_inputs_exit_2_and_leave_nothing(paper_step, tmp_path, capsys):
    _, _, _, write_step = _cad()
    from tests.cad.test_step import hostile_files

    good, _ = paper_step
    (tmp_path / "in").mkdir()
    bad = hostile_files(tmp_path / "in", good)
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeSphere

    write_step(BRepPrimAPI_MakeSphere(10.0).Shape(), tmp_path / "in" / "ball.step")
    cases = [[str(p), "-o", str(out_dir / "x.step")] for p in bad.values()]
    cases += [
        [str(tmp_path / "in" / "ball.step"), "-o", str(out_dir / "x.step")],      # no planar face
        [str(good), "-o", str(out_dir / "x.step"), "--face", "99"],              # out of range
        [str(good), "-o", str(out_dir / "x.step"), "--face", "0"],
        [str(good), "-o", str(out_dir / "nowhere" / "x.step")],                  # unwritable
        [str(good), "-o", str(out_dir)],                                          # a folder
        [str(good), "-o", str(out_dir / "x.txt")],                                # bad extension
        [str(good), "-o", str(out_dir / "x.step"), "--plot", str(out_dir / "p.jpg")],
        [str(good), "-o", str(out_dir / "x.step"), "--report", str(out_dir / "nowhere" / "r.json")],
        [str(good), "-o", str(good)],                                             # overwrites the input
        [str(good), "-o", str(out_dir / "x.step"), "--size", "-1"],
        [str(good), "-o", str(out_dir / "x.step"), "--size", "0", "--mesh", str(out_dir / "m.vtu")],
        [str(good), "-o", str(out_dir / "x.step"), "--size", "nan", "--mesh", str(out_dir / "m.vtu")],
        [str(good), "-o", str(out_dir / "x.step"), "--spacing", "-2"],
        [str(good), "-o", str(out_dir / "x.step"), "--mesh", str(out_dir / "m.stl")],        # unknown format
        [str(good), "-o", str(out_dir / "x.step"), "--mesh", str(out_dir / "m")],
        [str(good), "-o", str(out_dir / "x.step"), "--mesh", str(out_dir / "nowhere" / "m.vtu")],
        [str(good), "-o", str(out_dir / "x.step"), "--face", "two"],
        [str(good)],                                                              # no output
    ]
    capsys.readouterr()
    before = _listing(tmp_path / "in")
    for args in cases:
        assert main(["partition", *args]) == 2, args
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("medial-cad: error:"), (args, err)
        assert _listing(out_dir) == [], args
        assert _listing(tmp_path / "in") == before, args


def test_non_planar_face_by_number_exit_2(tmp_path, capsys):
    _, read_step, shape_faces, write_step = _cad()
    from tests.cad.occ_checks import area
    from tests.cad.test_step import plate_solid

    src = tmp_path / "plate.step"
    write_step(plate_solid(), src)
    faces = shape_faces(read_step(src))
    curved = next(i for i, f in enumerate(faces, 1) if area(f) == pytest.approx(2 * 3.141592653589793 * 200))
    assert main(["partition", str(src), "-o", str(tmp_path / "o.step"), "--face", str(curved)]) == 2
    err = capsys.readouterr().err
    assert "not planar" in err and err.count("\n") == 1
    assert not (tmp_path / "o.step").exists()


def test_info_lists_every_face(paper_step, tmp_path, capsys):
    path, faces = paper_step
    assert main(["info", str(path)]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == len(faces)
    from medial_cad.core import shapes

    for line, s, i in zip(lines, shapes.paper_set(), range(1, len(faces) + 1)):
        b = s.boundary()
        assert line.startswith(f"face {i}: planar, area ")
        assert f"{b.n_holes} holes, {len(b.corners)} corners" in line
    assert main(["info", str(tmp_path / "missing.step")]) == 2
    assert "no such file" in capsys.readouterr().err


# -- meshes (issues 5 and 6) ---------------------------------------------------


def _gmsh_transfinite(gmsh, step_path, report):
    """Mesh a --four-sided STEP file in gmsh as the report says: every curve
    transfinite with its interval count, every four-sided face transfinite
    with its four corners given, recombined. Returns quads and triangles
    per report face (by index)."""
    import numpy as np

    gmsh.model.occ.importShapes(str(step_path))
    gmsh.model.occ.synchronize()
    tags = [t for _, t in gmsh.model.getEntities(0)]
    xyz = np.array([gmsh.model.getValue(0, t, []) for t in tags])

    def point(p):
        d = np.linalg.norm(xyz - np.asarray(p), axis=1)
        k = int(np.argmin(d))
        assert d[k] < 1e-6, d[k]
        return tags[k]

    curves = [c for f in report["faces"] for c in f["four_sided"]["curves"]]
    for c in curves:
        c["ends"] = sorted([point(c["from"]), point(c["to"])])
    used = set()
    for _, tag in gmsh.model.getEntities(1):
        ends = sorted(abs(t) for _, t in gmsh.model.getBoundary([(1, tag)], oriented=False))
        near = [(np.linalg.norm(np.subtract(gmsh.model.getClosestPoint(1, tag, c["mid"])[0], c["mid"])), k)
                for k, c in enumerate(curves) if c["ends"] == ends]
        dist, k = min(near)
        assert dist < 1e-6 and k not in used
        used.add(k)
        gmsh.model.mesh.setTransfiniteCurve(tag, curves[k]["intervals"] + 1)
    assert len(used) == len(curves)  # every reported curve is one edge of the STEP file
    points_of = {s: {abs(t) for _, t in gmsh.model.getBoundary([(2, s)], combined=False, recursive=True)}
                 for _, s in gmsh.model.getEntities(2)}
    owner = {}
    for f in report["faces"]:
        for piece in f["four_sided"]["faces"]:
            corners = [point(p) for p in piece["corners_xyz"]]
            (surface,) = [s for s, pts in points_of.items() if set(corners) <= pts]
            assert surface not in owner
            owner[surface] = f["index"]
            gmsh.model.mesh.setTransfiniteSurface(surface, cornerTags=corners)
            gmsh.model.mesh.setRecombine(2, surface)
    assert set(owner) == set(points_of)  # every surface is a reported four-sided face
    gmsh.model.mesh.generate(2)
    counts = {}
    for surface, index in owner.items():
        kinds, elements, _ = gmsh.model.mesh.getElements(2, surface)
        got = dict(zip((int(k) for k in kinds), (len(e) for e in elements)))
        quads, tris = counts.get(index, (0, 0))
        counts[index] = (quads + got.get(3, 0), tris + got.get(2, 0))
    return counts


def test_four_sided_paper_faces_mesh_transfinite_in_gmsh_with_their_corners(paper_step, tmp_path, capsys):
    # every paper face, including faces with more than four vertices (a
    # neighbour's spoke or split ending mid-side, a circle's seam vertex)
    gmsh = pytest.importorskip("gmsh")
    src, faces = paper_step
    out, report_path = tmp_path / "four.step", tmp_path / "four.json"
    assert main(["partition", str(src), "-o", str(out), "--four-sided", "--mesh", str(tmp_path / "m.vtu"),
                 "--report", str(report_path)]) == 0
    report = json.loads(report_path.read_text())
    _, read_step, shape_faces, _ = _cad()
    from tests.cad.occ_checks import vertex_points

    extra = [len(vertex_points(f)) for f in shape_faces(read_step(out))]
    assert max(extra) > 4  # the corners matter: some faces have 5 to 8 vertices
    assert sum(len(f["four_sided"]["faces"]) for f in report["faces"]) == len(extra)
    gmsh.initialize(["-noenv"], readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        counts = _gmsh_transfinite(gmsh, out, report)
    finally:
        gmsh.finalize()
    assert len(counts) == len(faces)
    for f in report["faces"]:
        # quads only, and as many as medial_cad's own mesh at the same counts
        assert counts[f["index"]] == (f["mesh"]["quads"], 0), f["index"]


@pytest.fixture(scope="module")
def l_solid_step(tmp_path_factory):
    """An L-shaped plate extruded 10 high: 8 planar faces facing 6 ways."""
    _, _, _, write_step = _cad()
    from medial_cad.core import shapes
    from tests.cad.test_step import plate_solid

    path = tmp_path_factory.mktemp("l_solid") / "l.step"
    write_step(plate_solid(10.0, shapes.l_shape()), path)
    return path


@pytest.mark.parametrize("ext", [".vtu", ".msh", ".inp"])
def test_mesh_is_written_in_model_coordinates(l_solid_step, tmp_path, ext, capsys):
    import numpy as np

    meshio = pytest.importorskip("meshio")
    import medial_cad

    _, read_step, shape_faces, _ = _cad()
    from tests.cad.occ_checks import area

    mesh_path, report_path = tmp_path / f"l{ext}", tmp_path / "l.json"
    assert main(["partition", str(l_solid_step), "-o", str(tmp_path / "l_blocks.step"), "--size", "4",
                 "--mesh", str(mesh_path), "--report", str(report_path)]) == 0
    assert f"wrote {mesh_path}" in capsys.readouterr().out
    report = json.loads(report_path.read_text())
    faces = shape_faces(read_step(l_solid_step))
    assert [f["index"] for f in report["faces"]] == list(range(1, len(faces) + 1)) and len(faces) == 8
    ours = [medial_cad.partition(f).mesh(size=4.0) for f in faces]
    back = meshio.read(mesh_path)
    quads = back.get_cells_type("quad")
    assert len(back.points) == sum(m.n_points for m in ours)
    assert len(quads) == sum(m.n_quads for m in ours)
    # which face each quad belongs to: the cell data, the physical names or the element sets
    if ext == ".vtu":
        face_of = back.get_cell_data("face", "quad")
        block_of = back.get_cell_data("block", "quad")
    else:
        if ext == ".msh":
            names = {tag: name for name, (tag, _) in back.field_data.items()}
            groups = [names[t] for t in back.get_cell_data("gmsh:physical", "quad")]
        else:
            groups = [None] * len(quads)
            for name, (cells,) in back.cell_sets.items():
                for c in cells:
                    groups[c] = name
        face_of = np.array([int(g.split("_")[0][4:]) for g in groups])
        block_of = np.array([int(g.split("_")[1][5:]) for g in groups])
    start = 0
    for entry, mesh in zip(report["faces"], ours):
        i = entry["index"]
        mine = face_of == i
        assert mine.sum() == mesh.n_quads == entry["mesh"]["quads"]
        assert np.array_equal(np.nonzero(mine)[0], np.arange(start, start + mesh.n_quads))  # faces in order
        start += mesh.n_quads
        assert set(block_of[mine].tolist()) == set(range(1, len(entry["blocks"]) + 1))
        frame = entry["frame"]
        normal = np.cross(frame["x_axis"], frame["y_axis"])
        p = back.points[quads[mine]]
        assert np.abs((p.reshape(-1, 3) - frame["origin"]) @ normal).max() < 1e-9  # on the face's plane
        cross = sum(np.cross(p[:, k], p[:, (k + 1) % 4]) for k in range(4))
        signed = 0.5 * cross @ normal  # > 0: counter-clockwise about the face's normal
        assert signed.min() > 0
        assert signed.sum() == pytest.approx(area(faces[i - 1]), rel=1e-3)
        assert entry["mesh"]["conforming"] and entry["mesh"]["inverted"] == 0
        assert entry["mesh"]["size"] == 4.0 and entry["timings_ms"]["mesh"] > 0


def test_size_is_the_mesh_size(l_solid_step, tmp_path):
    meshio = pytest.importorskip("meshio")
    _, read_step, shape_faces, _ = _cad()
    from tests.cad.occ_checks import area

    faces = shape_faces(read_step(l_solid_step))
    top = max(range(len(faces)), key=lambda k: area(faces[k])) + 1
    for size in (8.0, 4.0):
        path = tmp_path / f"m{size:g}.vtu"
        assert main(["partition", str(l_solid_step), "-o", str(tmp_path / f"o{size:g}.step"), "--face", str(top),
                     "--size", f"{size:g}", "--spacing", "2", "--mesh", str(path)]) == 0
        quads = len(meshio.read(path).get_cells_type("quad"))
        assert quads == pytest.approx(area(faces[top - 1]) / size ** 2, rel=0.15)  # quads of about H x H
