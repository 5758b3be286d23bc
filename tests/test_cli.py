from medial_cad.cli import main


def test_demo_in_process(tmp_path, capsys):
    assert main(["demo", "-o", str(tmp_path / "out")]) == 0
    assert (tmp_path / "out" / "medial_axis.png").exists()
    out = capsys.readouterr().out
    for name in ("decomposition.png", "two_element_aerofoil_blocks.step", "report.json"):
        assert (tmp_path / "out" / name).stat().st_size > 0
        assert f"wrote {tmp_path / 'out' / name}" in out
    import json

    (face,) = json.loads((tmp_path / "out" / "report.json").read_text())["faces"]
    assert face["euler_characteristic"] == -1 and face["index_theorem_holds"]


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
