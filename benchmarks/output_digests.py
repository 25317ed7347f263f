"""Digest list of one `pipeline run`: every published output file and every stage artifact's decoded arrays.

A refactor that must not change what a run produces (issue 26's typed stage I/O) is checked by running the same
photo before and after and comparing the two lists::

    python benchmarks/output_digests.py run examples/chelsea_cat.png /tmp/before.json   # on the old tree
    python benchmarks/output_digests.py run examples/chelsea_cat.png /tmp/after.json    # on the new tree
    python benchmarks/output_digests.py compare /tmp/before.json /tmp/after.json        # exit 1 on a difference

Output files are compared byte for byte, except report.json (it holds timings and stage keys) and
``.animallift-output`` (it lists report.json's digest). A stage artifact is compared by what it decodes to, not by
its file layout (the codec may change: an image artifact became an npz field): each stage's arrays as sorted
(dtype, shape, sha256 of the bytes) triples, and each file of a directory artifact (the USD asset) by its bytes.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

SKIPPED_OUTPUTS = ("report.json", ".animallift-output")


def _sha(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _array_digest(a: np.ndarray) -> list:
    a = np.ascontiguousarray(a)
    return [str(a.dtype), list(a.shape), _sha(a.tobytes())]


def _decoded_arrays(entry: Path) -> list:
    """(dtype, shape, sha) of every array an artifact's payload decodes to, sorted; files of a directory by bytes."""
    found = []
    for f in sorted(p for p in entry.rglob("*") if p.is_file() and p.name != "manifest.json"):
        if f.suffix == ".npz":
            with np.load(f, allow_pickle=False) as z:
                found += [_array_digest(z[k]) for k in z.files]
        elif f.suffix == ".safetensors":
            from safetensors.numpy import load_file

            found += [_array_digest(v) for v in load_file(str(f)).values()]
        elif f.suffix in (".png", ".exr") and f.parent == entry:  # an image artifact's payload
            from animallift.imaging import read_pixels

            a = read_pixels(f)
            if a.shape[2] == 1:
                a = a[:, :, 0]
            found.append(_array_digest(a))
        elif f.suffix == ".json" and f.parent == entry:  # a json artifact: its data, not its layout
            found.append(["json", [], _sha(json.dumps(json.loads(f.read_text()), sort_keys=True).encode())])
        else:
            found.append(["file:" + f.relative_to(entry).as_posix(), [], _sha(f.read_bytes())])
    return sorted(found)


def digests(out_dir: Path, store: Path) -> dict:
    outputs = {p.relative_to(out_dir).as_posix(): _sha(p.read_bytes())
               for p in sorted(out_dir.rglob("*")) if p.is_file() and p.name not in SKIPPED_OUTPUTS}
    stages = {}
    for stage_dir in sorted(p for p in store.iterdir() if p.is_dir() and not p.name.startswith(("_", "."))):
        entries = [e for e in stage_dir.iterdir() if (e / "manifest.json").is_file()]
        if len(entries) != 1:
            raise SystemExit(f"{stage_dir}: expected one entry in a fresh store, found {len(entries)}")
        stages[stage_dir.name] = _decoded_arrays(entries[0])
    return {"outputs": outputs, "stages": stages}


def run(image: str, dest: Path) -> None:
    with tempfile.TemporaryDirectory(prefix="animallift-digests-") as tmp:
        out, store = Path(tmp) / "out", Path(tmp) / "store"
        cmd = [sys.executable, "-m", "animallift.cli", "run", image, "-o", str(out), "--artifacts", str(store),
               "--workers", "1"]
        subprocess.run(cmd, check=True)
        data = digests(out, store)
    dest.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    print(f"{len(data['outputs'])} output files, {len(data['stages'])} stage artifacts -> {dest}")


def compare(a: dict, b: dict) -> list[str]:
    problems = []
    for kind in ("outputs", "stages"):
        for name in sorted(set(a[kind]) | set(b[kind])):
            if name not in a[kind] or name not in b[kind]:
                problems.append(f"{kind} {name}: only in {'after' if name not in a[kind] else 'before'}")
            elif a[kind][name] != b[kind][name]:
                problems.append(f"{kind} {name}: differs")
    return problems


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("image")
    r.add_argument("dest", type=Path)
    d = sub.add_parser("dir", help="digest an existing OUT/<stem> folder and a fresh store")
    d.add_argument("out", type=Path)
    d.add_argument("store", type=Path)
    d.add_argument("dest", type=Path)
    c = sub.add_parser("compare")
    c.add_argument("before", type=Path)
    c.add_argument("after", type=Path)
    args = ap.parse_args(argv)
    if args.cmd == "run":
        run(args.image, args.dest)
    elif args.cmd == "dir":
        args.dest.write_text(json.dumps(digests(args.out, args.store), indent=1, sort_keys=True) + "\n")
    else:
        before, after = (json.loads(p.read_text()) for p in (args.before, args.after))
        problems = compare(before, after)
        for line in problems:
            print(line)
        n = len(before["outputs"]) + len(before["stages"])
        print(f"{'identical' if not problems else f'{len(problems)} differences'}: {len(before['outputs'])} "
              f"output files, {len(before['stages'])} stage artifacts compared")
        return 1 if problems else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
