import json

from animallift.cli import main


def test_template_command_writes_asset(tmp_path, capsys):
    out = tmp_path / "t"
    assert main(["template", "--out", str(out), "--species", "cat", "--seed", "1", "--res", "128"]) == 0
    for name in ("template.usdc", "template.obj", "part_labels.png", "uv_layout.png", "species.png", "posed.png",
                 "template.json"):
        assert (out / name).stat().st_size > 0, name
    rep = json.loads((out / "template.json").read_text())
    assert len(rep["joints"]) == 35
    from pxr import Usd, UsdSkel
    stage = Usd.Stage.Open(str(out / "template.usdc"))
    assert stage.GetDefaultPrim().IsA(UsdSkel.Root)
    obj = (out / "template.obj").read_text()
    assert obj.count("\nvt ") == rep["uv_vertices"] and obj.count("\nf ") == rep["triangles"]


def test_template_command_rejects_bad_species(tmp_path, capsys):
    assert main(["template", "--out", str(tmp_path), "--species", "horse"]) == 2
    err = capsys.readouterr().err
    assert "unknown --species 'horse'" in err and "dog" in err


def test_template_command_leaves_a_users_folder_alone(tmp_path, capsys):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "template.obj").write_text("the user's own model")
    assert main(["template", "--out", str(mine), "--res", "64"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "did not write (template.obj)" in err[0] and "new or empty folder" in err[0]
    assert [p.name for p in mine.iterdir()] == ["template.obj"]
    assert (mine / "template.obj").read_text() == "the user's own model"
    out = tmp_path / "t"  # its own folder is rewritten
    assert main(["template", "--out", str(out), "--res", "64"]) == 0
    assert main(["template", "--out", str(out), "--res", "64", "--species", "fox"]) == 0
