"""Several images in parallel on a dask.distributed LocalCluster (2 worker processes); kept under ~30 s."""
from pathlib import Path

import pytest

from animallift.engine import runner


@pytest.mark.timeout(120)
def test_local_cluster_parallel_images_with_one_failure(make_spec, store, tmp_path):
    images = []
    for i in range(3):
        p = tmp_path / f"img{i}.bin"
        p.write_bytes((b"FAIL" if i == 1 else b"") + bytes((j * (i + 3)) % 256 for j in range(2048)))
        images.append(str(p))
    seen = []
    res = runner.run(make_spec(), images, store, scheduler="local", out_dir=tmp_path / "out",
                     on_record=seen.append)
    assert res[1].records["encode"].status == "failed" and not res[1].outputs
    for r in (res[0], res[2]):
        assert {x.status for x in r.records.values()} == {"computed"}
        assert Path(r.outputs["usd"]).is_file()
    assert len(seen) == 7 * 3
    sync = runner.run(make_spec(), [images[0], images[2]], store)  # same cache, in-process: all cached
    assert all(x.status == "cached" for r in sync for x in r.records.values())
    assert [x.key for x in sync[0].records.values()] == [x.key for x in res[0].records.values()]
