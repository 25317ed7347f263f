"""Cache behaviour on the toy DAG: which stages ran (engine records AND the toy functions' own log)."""
import json
import subprocess
import sys
from pathlib import Path


from animallift.engine import runner
from animallift.engine.plan import Selection
from animallift.engine.store import Store

ALL = {"encode", "geometry", "fur", "texture_flow", "ae_decode", "strand_rebuild", "usd_export"}


def computed(results):
    return {r.name for r in results[0].records.values() if r.status == "computed"}


def test_cold_then_fully_cached(make_spec, store, image, toy_log, tmp_path):
    spec = make_spec()
    res = runner.run(spec, [str(image)], store, out_dir=tmp_path / "out")
    assert computed(res) == ALL and set(toy_log()) == ALL
    res2 = runner.run(spec, [str(image)], store, out_dir=tmp_path / "out")
    assert computed(res2) == set() and toy_log() == []
    assert {r.status for r in res2[0].records.values()} == {"cached"}
    assert [r.key for r in res[0].records.values()] == [r.key for r in res2[0].records.values()]
    out = res2[0].outputs
    assert Path(out["usd"]).read_text().startswith("#usda 1.0") and Path(out["texture"]).is_file()
    report = json.loads(Path(out["report"]).read_text())
    assert [s["name"] for s in report["stages"]] == list(spec.stages)


def test_cfg_scale_change_reruns_exactly_its_downstream(make_spec, store, image, toy_log):
    runner.run(make_spec(), [str(image)], store)
    toy_log()
    res = runner.run(make_spec(["texture_flow.cfg_scale=2.0"]), [str(image)], store)
    assert computed(res) == {"texture_flow", "ae_decode", "usd_export"}
    assert sorted(toy_log()) == ["ae_decode", "texture_flow", "usd_export"]
    # and back: the old entries are still there
    assert computed(runner.run(make_spec(), [str(image)], store)) == set()


def test_fur_param_leaves_geometry_and_texture_cached(make_spec, store, image):
    runner.run(make_spec(), [str(image)], store)
    assert computed(runner.run(make_spec(["fur.length=0.05"]), [str(image)], store)) == \
        {"fur", "strand_rebuild", "usd_export"}


def test_new_image_recomputes_everything(make_spec, store, image, tmp_path):
    runner.run(make_spec(), [str(image)], store)
    other = tmp_path / "dog.bin"
    other.write_bytes(bytes(range(255, -1, -1)) * 8)
    assert computed(runner.run(make_spec(), [str(other)], store)) == ALL


def test_file_param_enters_key_by_content(make_spec, store, image, tmp_path):
    w = tmp_path / "w.bin"
    w.write_bytes(b"\x01\x02")
    runner.run(make_spec([f"encode.weights={w}"]), [str(image)], store)
    moved = tmp_path / "moved.bin"
    w.rename(moved)
    assert computed(runner.run(make_spec([f"encode.weights={moved}"]), [str(image)], store)) == set()
    moved.write_bytes(b"\x01\x03")
    assert computed(runner.run(make_spec([f"encode.weights={moved}"]), [str(image)], store)) == ALL


def test_missing_manifest_is_recomputed(make_spec, store, image):
    res = runner.run(make_spec(), [str(image)], store)
    key = res[0].records["texture_flow"].key
    (store.entry_dir("texture_flow", key) / "manifest.json").unlink()
    res2 = runner.run(make_spec(), [str(image)], store)
    assert computed(res2) == {"texture_flow"}
    assert "manifest.json missing" in res2[0].records["texture_flow"].reason
    assert store.check("texture_flow", key, full=True)[0] is not None


def test_truncated_payload_is_recomputed(make_spec, store, image):
    res = runner.run(make_spec(), [str(image)], store)
    f = store.entry_dir("fur", res[0].records["fur"].key) / "data.npz"
    f.write_bytes(f.read_bytes()[:100])
    assert computed(runner.run(make_spec(), [str(image)], store)) == {"fur"}


def test_same_size_corruption_found_on_load_and_recomputed(make_spec, store, image, toy_log):
    res = runner.run(make_spec(), [str(image)], store)
    key = res[0].records["texture_flow"].key
    f = store.entry_dir("texture_flow", key) / "data.npz"
    data = bytearray(f.read_bytes())
    data[-1] ^= 0xFF  # same size: only the digest can tell
    f.write_bytes(bytes(data))
    toy_log()
    res2 = runner.run(make_spec(), [str(image)], store, selection=Selection(force=("ae_decode",)))
    assert computed(res2) == {"texture_flow", "ae_decode"}
    assert "digest mismatch" in res2[0].records["texture_flow"].reason
    assert sorted(toy_log()) == ["ae_decode", "texture_flow"]
    assert store.check("texture_flow", key, full=True)[0] is not None


def test_force_only_until(make_spec, store, image):
    spec = make_spec()
    res = runner.run(spec, [str(image)], store, selection=Selection(until="geometry"))
    assert set(res[0].records) == {"encode", "geometry"} and computed(res) == {"encode", "geometry"}
    assert computed(runner.run(spec, [str(image)], store, selection=Selection(force=("geometry",)))) == \
        ALL - {"encode", "geometry"} | {"geometry"}
    assert computed(runner.run(spec, [str(image)], store, selection=Selection(only=("fur",), force=("fur",)))) \
        == {"fur"}
    res = runner.run(spec, [str(image)], store, selection=Selection(from_="ae_decode"))
    assert set(res[0].records) == {"ae_decode", "usd_export"}


def test_failing_image_does_not_lose_the_other(make_spec, store, image, tmp_path):
    bad = tmp_path / "bad.bin"
    bad.write_bytes(b"FAIL" + bytes(100))
    res = runner.run(make_spec(), [str(bad), str(image)], store, out_dir=tmp_path / "out")
    assert res[0].records["encode"].status == "failed" and "cannot read" in res[0].records["encode"].reason
    assert res[0].records["geometry"].status == "skipped" and not res[0].outputs
    assert computed(res[1:]) == ALL and Path(res[1].outputs["usd"]).is_file()


def test_store_put_race_first_rename_wins(store):
    from animallift.engine.keys import key_of

    import numpy as np
    from engine_toy import Mesh

    key = key_of({"x": 1})
    e1, won1 = store.put("geometry", key, Mesh(np.zeros((1, 3), np.float32)), {"codec": "arrays"})
    e2, won2 = store.put("geometry", key, Mesh(np.ones((1, 3), np.float32)), {"codec": "arrays"})
    assert won1 and not won2 and e1.path == e2.path
    assert store.load(e2, Mesh).vertices.tolist() == [[0, 0, 0]]  # the loser uses the winner's value
    assert not list(store.leftovers())


_CONCURRENT = """
import sys, json
sys.path.insert(0, {here!r})
from engine_toy import toy_pipeline, toy_registry
from animallift.engine.spec import parse_spec
from animallift.engine.store import Store
from animallift.engine import runner
spec = parse_spec(toy_pipeline(), registry=toy_registry(), overrides=["geometry.vertices=20000", "fur.res=64"])
res = runner.run(spec, [{image!r}], Store({root!r}))
print(json.dumps(res[0].to_json()["stages"]))
"""


def test_two_concurrent_processes_agree(store, image):
    code = _CONCURRENT.format(here=str(Path(__file__).parent), image=str(image), root=str(store.root))
    procs = [subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True) for _ in range(2)]
    outs = [p.communicate(timeout=120) for p in procs]
    assert all(p.returncode == 0 for p in procs), [o[1] for o in outs]
    a, b = (json.loads(o[0].strip().splitlines()[-1]) for o in outs)
    assert [s["key"] for s in a] == [s["key"] for s in b]
    for s in a:
        assert store.check(s["name"], s["key"], full=True)[0] is not None
    assert not list(store.leftovers())
    assert all(len(list(store.keys(st))) == 1 for st in store.stages())


def test_threads_scheduler_matches_sync(make_spec, store, image, tmp_path):
    a = runner.run(make_spec(), [str(image)], store, scheduler="threads")
    assert computed(a) == ALL
    b = runner.run(make_spec(), [str(image)], Store(tmp_path / "other"), scheduler="sync")
    assert [r.key for r in a[0].records.values()] == [r.key for r in b[0].records.values()]
