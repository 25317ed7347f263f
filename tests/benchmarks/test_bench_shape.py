"""bench_shape: the v1 configuration, the eval command it runs, and how it reads an eval --out folder."""
import json
from pathlib import Path

from bench_loader import load_bench


def _bench():
    return load_bench("bench_shape")


def test_v1_is_the_heads_species_on_the_full_frame():
    bench = _bench()
    cfgs = bench.configurations(256)
    assert cfgs["default"] == () and "learned" not in cfgs
    assert {"geometry.species_from=head", "geometry.shape_prior=species_means", "recognize.bbox=[0,0,256,256]",
            "encode.fill=1.0", "recognize.margin=0"} == set(cfgs["v1"])
    assert "geometry.prior_head=RUN/final" in bench.configurations(64, "RUN/final")["learned"]
    argv = bench.eval_argv(Path("D"), "test", 5, 7, Path("O"), cfgs["v1"])
    assert argv[2:4] == ["animallift.cli", "eval"] and argv.count("--set") == 5
    assert argv[argv.index("--limit") + 1] == "5" and "--no-render" in argv and "--json" in argv


def test_read_results_per_method_and_species(tmp_path):
    bench = _bench()
    rows = [{"method": "model", "condition": "clean", "cd_l1": 0.02}, {"method": "model", "condition": "blur",
                                                                         "cd_l1": 0.5},
            {"method": "mean_template", "condition": "clean", "cd_l1": 0.03}]
    (tmp_path / "results.json").write_text(json.dumps({"rows": rows}))
    (tmp_path / "per_sample.csv").write_text(
        "sample,species,breed,view,method,condition,cd_l1\n"
        "1,cat,tabby,0,model,clean,0.01\n2,cat,tabby,0,model,clean,0.03\n3,lion,lion,0,model,clean,0.02\n"
        "3,lion,lion,0,model,blur,0.9\n1,cat,tabby,0,mean_template,clean,0.05\n")
    r = bench.read_results(tmp_path)
    assert r["rows"] == {"model": 0.02, "mean_template": 0.03} and r["n"] == 3
    assert r["species"]["model"] == {"cat": 0.02, "lion": 0.02}


def test_not_a_dataset_is_one_line_exit_2(tmp_path, capsys):
    bench = _bench()
    code = bench.main(["--data", str(tmp_path), "--split", "val", "--json", ""])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "pipeline datagen" in err[0]
