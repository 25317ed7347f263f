"""The library entry point behind ``pipeline run``: plan, execute (retrying entries found corrupt while
loading), record the run in the store's run index, and publish outputs to OUT atomically."""
from __future__ import annotations

import datetime as _dt
import json
import os
import shutil
import tempfile
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from animallift.engine.graph import StageRecord, execute
from animallift.engine.params import params_to_data
from animallift.engine.plan import ImagePlan, Selection, image_input, plan_image
from animallift.engine.spec import PipelineSpec
from animallift.engine.store import Store

_MAX_ATTEMPTS = 3


@dataclass
class ImageResult:
    """One image's run: records per stage (selected or loaded), outputs label -> path in OUT."""

    image: str
    digest: str
    records: dict[str, StageRecord]
    outputs: dict[str, str] = field(default_factory=dict)

    @property
    def failed(self) -> list[StageRecord]:
        return [r for r in self.records.values() if r.status in ("failed", "corrupt")]

    def to_json(self) -> dict:
        return {"stages": [r.public() for r in self.records.values()], "outputs": dict(self.outputs)}


def run(spec: PipelineSpec, images: list[str], store: Store, *, selection: Selection = Selection(),
        scheduler: str = "sync", out_dir: str | os.PathLike | None = None,
        on_record: Callable[[StageRecord], None] | None = None, progress: bool = False) -> list[ImageResult]:
    """Run ``spec`` on every image (paths); failures are in the results, never raised per image."""
    inputs = [image_input(p) for p in images]
    plans = [plan_image(spec, img, store, selection) for img in inputs]
    merged: list[dict[str, StageRecord]] = [{} for _ in plans]
    todo = list(range(len(plans)))
    for attempt in range(_MAX_ATTEMPTS):
        recs = execute(spec, [plans[i] for i in todo], store, scheduler=scheduler, on_record=on_record,
                       progress=progress)
        retry = []
        for i, r in zip(todo, recs):
            _merge(merged[i], r)
            corrupt = [x for x in r.values() if x.status == "corrupt"]
            if corrupt and attempt + 1 < _MAX_ATTEMPTS:
                for x in corrupt:
                    store.discard(x.name, x.key)
                retry.append(i)
        if not retry:
            break
        todo = retry
        plans_retry = {i: plan_image(spec, inputs[i], store, _without_force(selection, merged[i])) for i in retry}
        for i in retry:
            plans[i] = plans_retry[i]
    results = []
    for img, plan, recs in zip(inputs, plans, merged):
        res = ImageResult(img.path, img.digest, recs)
        _record_run(store, spec, plan, res)
        if out_dir is not None and not res.failed:
            res.outputs = publish(res, spec, Path(out_dir) / _out_name(img, inputs))
        results.append(res)
    return results


def _without_force(sel: Selection, done: dict[str, StageRecord]) -> Selection:
    """A retry must not recompute forced stages that already recomputed in the first attempt."""
    keep = tuple(s for s in sel.force if done.get(s) is None or done[s].status != "computed")
    return Selection(sel.only, sel.from_, sel.until, keep)


def _merge(into: dict[str, StageRecord], new: dict[str, StageRecord]) -> None:
    for name, rec in new.items():
        old = into.get(name)
        if old is not None and old.status == "computed" and rec.status == "cached":
            old.outputs, old.asset_dir = rec.outputs or old.outputs, rec.asset_dir or old.asset_dir
            continue  # computed in an earlier attempt: report that, not the reload
        if old is not None and old.status == "corrupt" and rec.status == "computed":
            rec.reason = old.reason
        into[name] = rec


def _out_name(img, inputs) -> str:
    stem = Path(img.path).stem
    same = [i for i in inputs if Path(i.path).stem == stem and i.digest != img.digest]
    return f"{stem}-{img.digest[:8]}" if same else stem


def _record_run(store: Store, spec: PipelineSpec, plan: ImagePlan, res: ImageResult) -> None:
    prev = store.last_run(res.digest) or {}
    stages = dict(prev.get("stages", {}))
    for name, sp in plan.stages.items():
        rec = res.records.get(name)
        if rec is not None and rec.status in ("computed", "cached"):
            stages[name] = sp.key
    store.record_run(res.digest, {
        "image": res.image, "digest": res.digest, "pipeline": spec.source, "stages": stages,
        "params": {n: params_to_data(st.params) for n, st in spec.stages.items()},
        "time": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "statuses": {n: r.status for n, r in res.records.items()}})


def publish(res: ImageResult, spec: PipelineSpec, dest: Path) -> dict[str, str]:
    """Copy published directory artifacts + report.json into ``dest`` atomically (temp dir, then rename)."""
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{dest.name}.", dir=dest.parent))
    try:
        outputs: dict[str, str] = {}
        for rec in res.records.values():
            if not rec.asset_dir:
                continue
            shutil.copytree(rec.asset_dir, tmp, dirs_exist_ok=True)
            for label, path in rec.outputs.items():
                outputs[label] = str(dest / Path(path).relative_to(rec.asset_dir))
        outputs["report"] = str(dest / "report.json")
        report = {"image": res.image, "image_sha256": res.digest, "pipeline": spec.source,
                  "params": {n: params_to_data(st.params) for n, st in spec.stages.items()},
                  "implementations": {n: st.implementation for n, st in spec.stages.items()},
                  **res.to_json(), "outputs": outputs}
        (tmp / "report.json").write_text(json.dumps(report, indent=1, sort_keys=True) + "\n")
        old = None
        if dest.exists():
            old = dest.parent / f".{dest.name}.old-{uuid.uuid4().hex[:8]}"
            os.rename(dest, old)
        os.rename(tmp, dest)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
        return outputs
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
