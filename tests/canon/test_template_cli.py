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
