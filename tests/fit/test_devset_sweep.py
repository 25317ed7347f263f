"""The devset sweep (slow): `pipeline run` on the research photos, then every asset's USD `photo` clip,
skinned by usd-core and projected with asset.json's K / world_to_camera, covers the project's mask as its
recorded IoU says, with a mean that stays above the level measured when the fit was written (RESULTS.md), and
covers the hand-traced masks of benchmarks/devset_masks with the bar's mean IoU (issue 23: ≥ 0.70)."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
PHOTOS = Path(os.environ.get("ANIMALLIFT_DEVSET", ROOT.parent.parent / "shared" / "photos"))


@pytest.mark.slow
def test_devset_photo_clips_reproject_to_their_iou(tmp_path):
    if not PHOTOS.is_dir():
        pytest.skip(f"no devset at {PHOTOS} (set ANIMALLIFT_DEVSET)")
    out, art = tmp_path / "out", Path(os.environ.get("PIPELINE_ARTIFACTS", ROOT / "artifacts"))
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    r = subprocess.run([sys.executable, "-m", "animallift.cli", "run", str(PHOTOS), "-o", str(out), "--artifacts",
                        str(art), "--pipeline", str(ROOT / "pipeline.yaml")], env=env, capture_output=True,
                       text=True, timeout=3600)
    assert r.returncode == 0, r.stderr[-2000:]
    report = tmp_path / "fit.json"
    r = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_photo_fit.py"), str(out), "--artifacts",
                        str(art), "--masks", str(ROOT / "benchmarks" / "devset_masks"), "--report", str(report), "--sheet", str(tmp_path / "sheet.png")], env=env,
                       capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, r.stderr[-2000:]
    rows = json.loads(report.read_text())["photos"]
    assert len(rows) >= 20
    for row in rows:
        assert row["iou_own_mask"] == pytest.approx(row["iou_recorded"], abs=0.01), row
    assert np.mean([row["iou_own_mask"] for row in rows]) >= 0.6
    assert np.mean([row["iou_traced"] for row in rows]) >= 0.70
