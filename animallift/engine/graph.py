"""Turn image plans into one dask graph and run it (synchronous, threads, or dask.distributed).

Each computing stage is a node: check the store again (a concurrent run may have filled it) → hit: load;
miss: compute + store. Cached values that a computing stage needs are load nodes. Node functions never raise:
a failure becomes a ``failed`` record and its consumers ``skipped``, so one failing image never loses the
others. Dask keys are ``<stage>-<cache key>``, so identical work across images is done once. The graph uses
dask's documented graph format (a dict of ``(callable, *args)`` tuples whose string args name other keys); the
job travels inside a ``functools.partial``, so dask never looks into it for keys.
"""
from __future__ import annotations

import errno
import functools
import os
import shutil
import time
import traceback
from dataclasses import dataclass, field
from typing import Any, Callable

from animallift.engine.errors import CorruptEntryError, PipelineError
from animallift.engine.plan import ImagePlan
from animallift.engine.spec import PipelineSpec
from animallift.engine.stage import IMAGE, ImageInput, StageContext, StageDecl
from animallift.engine.store import Store, io_problem, library_versions
from animallift.errors import AnimalLiftError


@dataclass
class StageRecord:
    """Outcome of one stage for one image. status: computed | cached | failed | skipped | corrupt."""

    name: str
    status: str
    seconds: float
    key: str
    reason: str = ""
    error: str = ""
    user_error: bool = False  # a one-line AnimalLiftError (bad input, checkpoint, full cache): no traceback, exit 2
    outputs: dict[str, str] = field(default_factory=dict)  # published label -> absolute path in the store
    asset_dir: str = ""

    def public(self) -> dict:
        return {"name": self.name, "status": self.status, "seconds": round(self.seconds, 4), "key": self.key}


@dataclass
class Output:
    """What a node hands to its consumers: the loaded value (None on failure) and its record."""

    value: Any
    record: StageRecord


@dataclass(frozen=True)
class NodeJob:
    """Everything a worker needs to load or compute one stage (plain data + the declaration)."""

    store_root: str
    stage: str
    key: str
    decl: StageDecl
    params: Any
    input_names: tuple[str, ...]
    manifest: dict
    mode: str  # "compute" | "load"
    force: bool
    publish: bool
    image: ImageInput | None
    reason: str = ""


def dask_key(stage: str, key: str) -> str:
    return f"{stage}-{key}"


def record_key(stage: str, key: str) -> str:
    return f"record-{stage}-{key}"


def _published(rec: StageRecord, value: Any) -> None:
    from animallift.engine.codecs import DirectoryArtifact

    if isinstance(value, DirectoryArtifact):
        rec.asset_dir = str(value.root)
        rec.outputs = {k: str(value.root / v) for k, v in value.outputs.items()}


def run_node(job: NodeJob, *upstream: Output) -> Output:
    """Load or compute one stage; never raises for stage errors (they become a failed record)."""
    store = Store(job.store_root)
    t0 = time.perf_counter()
    for up in upstream:
        if up.record.status in ("failed", "skipped", "corrupt"):
            return Output(None, StageRecord(job.stage, "skipped", 0.0, job.key, f"upstream {up.record.name} "
                                            f"{up.record.status}"))
    scratch = None
    try:
        entry, _ = store.check(job.stage, job.key)
        if job.mode == "load" or (entry is not None and not job.force):
            if entry is None:
                raise CorruptEntryError(job.stage, job.key, "entry vanished after planning")
            value = store.load(entry, job.decl.output)
            rec = StageRecord(job.stage, "cached", time.perf_counter() - t0, job.key)
        else:
            inputs = {name: up.value for name, up in zip(job.input_names, upstream)}
            inputs.update({name: job.image for name, src in job.manifest["inputs"].items() if src == IMAGE})
            scratch = store.scratch_dir(job.stage)
            value = job.decl(job.params, inputs, StageContext(job.stage, job.key, scratch))
            compute_s = time.perf_counter() - t0
            manifest = dict(job.manifest, codec=job.decl.codec, deterministic=job.decl.deterministic,
                            libraries=library_versions(), timings={"compute_s": round(compute_s, 6)})
            # --force replaces the old entry only once the new one is complete: an interrupted --force keeps it
            entry, won = store.put(job.stage, job.key, value, manifest, replace=entry is not None)
            value = store.load(entry, job.decl.output) if (not won or job.decl.codec == "directory") else value
            rec = StageRecord(job.stage, "computed", time.perf_counter() - t0, job.key, job.reason)
        if job.publish:
            _published(rec, value)
        return Output(value, rec)
    except CorruptEntryError as exc:
        return Output(None, StageRecord(job.stage, "corrupt", time.perf_counter() - t0, job.key, exc.reason))
    except AnimalLiftError as exc:  # bad input, checkpoint or parameter: the message names problem and fix
        return Output(None, StageRecord(job.stage, "failed", time.perf_counter() - t0, job.key, str(exc),
                                        user_error=True))
    except OSError as exc:
        if exc.errno is None or not _writing(exc, store):
            err = f"{type(exc).__name__}: {exc}"
            return Output(None, StageRecord(job.stage, "failed", time.perf_counter() - t0, job.key, err,
                                            traceback.format_exc(limit=8)))
        msg = io_problem(exc, f"cache {store.root}", "free space or pass --artifacts with a writable folder")
        return Output(None, StageRecord(job.stage, "failed", time.perf_counter() - t0, job.key, msg,
                                        user_error=True))
    except Exception as exc:  # a stage failure is data: report it, let other images go on
        if _store_full(store):  # e.g. USD's writer failing in the middle of a layer: say what really happened
            msg = io_problem(OSError(errno.ENOSPC, os.strerror(errno.ENOSPC)), f"cache {store.root}",
                             "free space or pass --artifacts with a writable folder")
            return Output(None, StageRecord(job.stage, "failed", time.perf_counter() - t0, job.key, msg,
                                            user_error=True))
        err = f"{type(exc).__name__}: {exc}"
        return Output(None, StageRecord(job.stage, "failed", time.perf_counter() - t0, job.key, err,
                                        traceback.format_exc(limit=8)))
    finally:
        if scratch is not None and scratch.exists():
            shutil.rmtree(scratch, ignore_errors=True)


FULL_BELOW = 1 << 20
"""A stage that fails while its store has less than this free (1 MiB) failed because the store is full."""


def _store_full(store: Store) -> bool:
    """Whether the store's filesystem is (nearly) full now: libraries that write files themselves (USD's
    layer writer) report a full disk as their own error type, with a page of traceback."""
    try:
        return shutil.disk_usage(store.root).free < FULL_BELOW
    except OSError:
        return False


def _writing(exc: OSError, store: Store) -> bool:
    """Whether an OSError is the store's disk refusing a write (full, read-only), not a stage's bug."""
    import errno

    codes = {errno.ENOSPC, errno.EDQUOT, errno.EFBIG, errno.EROFS, errno.EACCES, errno.EPERM}
    name = str(getattr(exc, "filename", "") or "")
    return exc.errno in codes and (not name or name.startswith(str(store.root)))


def record_of(out: Output) -> StageRecord:
    return out.record


def build_graph(spec: PipelineSpec, plans: list[ImagePlan], store: Store) -> tuple[dict, list[list[str]]]:
    """(dask graph, per image: the record keys to gather in stage order)."""
    dsk: dict[str, tuple] = {}
    wanted: list[list[str]] = []
    for plan in plans:
        keys = []
        for name, sp in plan.stages.items():
            if sp.status == "skip" or (sp.status == "cached" and not sp.load):
                continue
            st = spec.stages[name]
            srcs = [(inp, src) for inp, src in st.inputs.items() if src != IMAGE]
            mode = "compute" if sp.status == "compute" else "load"
            job = NodeJob(str(store.root), name, sp.key, st.decl, st.params,
                          tuple(inp for inp, _ in srcs) if mode == "compute" else (),
                          dict(sp.ingredients, code_files=sp.code_files, inputs=dict(st.inputs),
                               image_path=plan.image.path),
                          mode, sp.reason.startswith("forced"), sp.publish, plan.image, sp.reason)
            refs = [dask_key(src, plan.stages[src].key) for _, src in srcs] if mode == "compute" else []
            dk = dask_key(name, sp.key)
            dsk[dk] = (functools.partial(run_node, job), *refs)
            dsk[record_key(name, sp.key)] = (record_of, dk)
            keys.append(record_key(name, sp.key))
        wanted.append(keys)
    return dsk, wanted


def execute(spec: PipelineSpec, plans: list[ImagePlan], store: Store, *, scheduler: str = "sync",
            on_record: Callable[[StageRecord], None] | None = None, progress: bool = False,
            workers: int | None = None) -> list[dict[str, StageRecord]]:
    """Run the plans; returns per image the records of the stages that ran, were loaded or failed.

    scheduler: ``sync`` (in-process, for tests), ``threads``, ``local`` (a LocalCluster) or a scheduler address.
    """
    dsk, wanted = build_graph(spec, plans, store)
    flat = sorted({k for ks in wanted for k in ks})
    echo = _InOrder(plans, on_record) if on_record is not None else None
    if echo is not None:  # cached stages nobody needs to load: no node, reported in their place
        for plan in plans:
            for name, sp in plan.stages.items():
                if sp.status == "cached" and not sp.load:
                    echo(StageRecord(name, "cached", 0.0, sp.key))
    results: dict[str, StageRecord] = {}
    if flat:
        if scheduler in ("sync", "threads"):
            results = _run_local(dsk, flat, scheduler, echo)
        else:
            results = _run_distributed(dsk, flat, scheduler, echo, progress, workers or len(plans))
    if echo is not None:
        echo.flush()
    out = []
    for plan, keys in zip(plans, wanted):
        recs = {results[k].name: results[k] for k in keys}
        ordered = {}
        for name, sp in plan.stages.items():
            if name in recs:
                ordered[name] = recs[name]
            elif sp.status == "cached":
                ordered[name] = StageRecord(name, "cached", 0.0, sp.key)
        out.append(ordered)
    return out


class _InOrder:
    """Passes records on in the plans' stage order (the spec's topological order, ties in YAML order) as soon
    as every earlier one has arrived, so the printed order is the same on every run whatever order the
    scheduler finished them in."""

    def __init__(self, plans: list[ImagePlan], sink: Callable[[StageRecord], None]):
        self._order = [(name, sp.key) for plan in plans for name, sp in plan.stages.items() if sp.status != "skip"]
        self._sink, self._next, self._held = sink, 0, {}

    def __call__(self, rec: StageRecord) -> None:
        self._held.setdefault((rec.name, rec.key), []).append(rec)
        while self._next < len(self._order) and self._held.get(self._order[self._next]):
            self._sink(self._held[self._order[self._next]].pop(0))
            self._next += 1

    def flush(self) -> None:
        """The rest (work shared between images reports once): in the stage order, then as they came."""
        for k in self._order[self._next:]:
            if self._held.get(k):
                self._sink(self._held[k].pop(0))
        for recs in self._held.values():
            for rec in recs:
                self._sink(rec)
        self._held, self._next = {}, len(self._order)


def _run_local(dsk, keys, scheduler, on_record):
    import dask
    from dask.callbacks import Callback

    class _Echo(Callback):
        def _posttask(self, key, result, dsk, state, id):
            if on_record is not None and isinstance(result, Output):  # the node itself: true completion order
                on_record(result.record)

    get = dask.get if scheduler == "sync" else dask.threaded.get
    with _Echo():
        values = get(dsk, keys)
    return dict(zip(keys, values))


class LocalPool:
    """``with LocalPool(n) as client``: a dask Client on a LocalCluster of ``n`` single-threaded worker processes
    (at most the CPU count), closed on exit. The workers inherit this process's environment (OMP_NUM_THREADS=1
    from ``pipeline run``), so their float reductions match the in-process path."""

    def __init__(self, n_workers: int):
        self.n = max(1, min(n_workers, os.cpu_count() or 1))
        self._cluster = self._client = None

    def __enter__(self):
        import logging
        import warnings

        from distributed import Client, LocalCluster

        from animallift.cluster_env import worker_environ

        # CRITICAL, not ERROR: workers shutting down log "Stream is closed" tracebacks at ERROR, which a user
        # cannot act on and which broke the one-line-per-problem rule of a batch's stderr.
        # worker_environ: no MALLOC_TRIM_THRESHOLD_ in the workers (it doubled a datagen worker's CPU, issue 25)
        with warnings.catch_warnings(), worker_environ():  # its diagnostics server moves off a busy port: fine
            warnings.filterwarnings("ignore", message="Port .* is already in use")
            self._cluster = LocalCluster(n_workers=self.n, threads_per_worker=1, processes=True,
                                         dashboard_address=None, silence_logs=logging.CRITICAL)
        try:
            self._client = Client(self._cluster)
        except BaseException:
            self._cluster.close()
            raise
        return self._client

    def __exit__(self, *exc) -> None:
        self._client.close()
        self._cluster.close()


def _run_distributed(dsk, keys, address, on_record, progress, n_workers):
    from distributed import Client

    if address == "local":
        with LocalPool(n_workers) as client:
            return _gather(client, dsk, keys, on_record, progress)
    try:
        client = Client(address)
    except (OSError, TimeoutError, ValueError) as exc:
        raise PipelineError(f"--scheduler {address}: cannot reach a dask scheduler there ({type(exc).__name__}); "
                            f"start one (`dask scheduler`) or use --scheduler local|sync") from None
    try:
        return _gather(client, dsk, keys, on_record, progress)
    finally:
        client.close()


def _gather(client, dsk, keys, on_record, progress):
    from distributed import as_completed

    futures = client.get(dsk, keys, sync=False)
    by_future = dict(zip(futures, keys))
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(futures), unit="stage", desc="pipeline", leave=False)
    results = {}
    for fut in as_completed(futures):
        rec = fut.result()
        results[by_future[fut]] = rec
        if bar is not None:
            bar.update(1)
        if on_record is not None:
            on_record(rec)
    if bar is not None:
        bar.close()
    return results
