"""Why a stage would rerun: compare its current key ingredients with the manifest of the entry the last run
on this image used ("param texture_flow.cfg_scale 3.0→2.0", "upstream geometry key changed")."""
from __future__ import annotations

from dataclasses import dataclass

from animallift.engine.keys import canonical_json
from animallift.engine.plan import stage_keys
from animallift.engine.spec import PipelineSpec
from animallift.engine.stage import IMAGE, ImageInput
from animallift.engine.store import Store


@dataclass
class Explanation:
    stage: str
    key: str
    cached: bool
    reasons: list[str]


def _fmt(v) -> str:
    return canonical_json(v) if isinstance(v, (list, dict)) or v is None else str(v)


def diff_ingredients(spec: PipelineSpec, stage: str, old: dict, new: dict, old_code: dict, new_code: dict) -> list[str]:
    """Human-readable differences between two key-ingredient dicts of ``stage``."""
    out = []
    for field in ("implementation", "version"):
        if old.get(field) != new.get(field):
            out.append(f"{field} {old.get(field)}→{new.get(field)}")
    if old.get("code") != new.get("code"):
        changed = sorted(k for k in set(old_code) | set(new_code) if old_code.get(k) != new_code.get(k))
        out.append("code changed: " + (", ".join(changed[:5]) + (" …" if len(changed) > 5 else "") or "?"))
    op, np_ = old.get("params", {}), new.get("params", {})
    for k in sorted(set(op) | set(np_)):
        if op.get(k) != np_.get(k):
            out.append(f"param {stage}.{k} {_fmt(op.get(k))}→{_fmt(np_.get(k))}")
    of, nf = old.get("files", {}), new.get("files", {})
    for k in sorted(set(of) | set(nf)):
        if of.get(k) != nf.get(k):
            out.append(f"file {stage}.{k} changed (content digest)")
    ou, nu = old.get("upstream", {}), new.get("upstream", {})
    for k in sorted(set(ou) | set(nu)):
        if ou.get(k) != nu.get(k):
            src = spec.stages[stage].inputs.get(k, k)
            out.append("input image changed" if src == IMAGE else f"upstream {src} key changed")
    if not out and old.get("schema") != new.get("schema"):
        out.append(f"key schema {old.get('schema')}→{new.get('schema')}")
    return out


def explain(spec: PipelineSpec, image: ImageInput, store: Store) -> list[Explanation]:
    """One Explanation per stage, in pipeline order."""
    last = store.last_run(image.digest) or {}
    prev_keys = last.get("stages", {})
    out = []
    for name, (key, ing, code_files) in stage_keys(spec, image, store.digests).items():
        entry, reason = store.check(name, key)
        if entry is not None:
            out.append(Explanation(name, key, True, []))
            continue
        reasons = [] if reason == "no cache entry" else [reason]
        prev = prev_keys.get(name)
        if prev is None:
            reasons.append("no cache entry (never run on this image)")
        else:
            old, _ = store.check(name, prev)
            if old is None:
                reasons.append(f"no cache entry (the last run's entry {prev[:12]} is gone)")
            else:
                m = old.manifest
                old_ing = {k: m.get(k) for k in ing}
                reasons += diff_ingredients(spec, name, old_ing, ing, m.get("code_files", {}), code_files)
                reasons = reasons or ["no cache entry"]
        out.append(Explanation(name, key, False, reasons))
    return out
