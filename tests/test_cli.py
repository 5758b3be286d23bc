from medial_cad.cli import main


def test_demo_in_process(tmp_path, capsys):
    assert main(["demo", "-o", str(tmp_path / "out")]) == 0
    assert (tmp_path / "out" / "medial_axis.png").exists()
    assert "wrote" in capsys.readouterr().out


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
