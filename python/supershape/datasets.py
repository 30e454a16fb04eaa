"""Datasets beyond one file: a folder tree or a manifest of paths, fitted or abstracted with
one JSON line per input (``{"file", <fit document>}`` or ``{"file", "error"}``), resumable.

On one machine, :func:`run_local` uses every core (rayon, in Rust). Across machines,
:func:`run_ray` sends chunks of inputs to Ray tasks; the driver alone writes the results file,
so the workers need the inputs (a shared file system) and nothing else. The same work for a
Slurm array, with no Python at all::

    supershape fit --manifest list.txt --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT \\
        --out results_$SLURM_ARRAY_TASK_ID.jsonl

>>> import supershape.datasets as ds                                      # doctest: +SKIP
>>> ds.run_ray("scans/", "fits.jsonl", job="fit", outlier_ratio=None)    # doctest: +SKIP
{'total': 12000, 'skipped': 0, 'succeeded': 11998, 'failed': 2}
"""

from __future__ import annotations

import json
import os
import sys
import time
from typing import Any, Dict, Iterable, List, Optional, Sequence, Set, Union

from . import _native

__all__ = ["inputs", "shard", "finished", "run_local", "run_ray", "job_spec"]

Source = Union[str, os.PathLike, Sequence[Union[str, os.PathLike]]]


def inputs(source: Source) -> List[str]:
    """The inputs of a run: every cloud or mesh file under a folder (any depth, sorted), the
    paths a manifest file lists (one per line, relative to the manifest, ``#`` comments), or a
    list of paths as given."""
    if isinstance(source, (str, os.PathLike)):
        path = os.fspath(source)
        return _native.inputs_in_tree(path) if os.path.isdir(path) else _native.read_manifest(path)
    return [os.fspath(p) for p in source]


def shard(paths: Sequence[str], index: int, count: int) -> List[str]:
    """Share ``index`` of ``count`` (0-based): the inputs at positions k with k mod count =
    index, as ``--shard index/count`` selects them."""
    if not (count > 0 and 0 <= index < count):
        raise ValueError(f"invalid shard {index}/{count}: expected 0 <= index < count")
    return list(paths[index::count])


def finished(out: Union[str, os.PathLike]) -> Set[str]:
    """The inputs a results file already holds a line for (a torn last line does not count)."""
    return set(_native.finished_inputs(os.fspath(out)))


def job_spec(job: str = "fit", **options: Any) -> str:
    """The job as the Rust side reads it: ``job`` is ``"fit"`` (options ``method``,
    ``outlier_ratio``, ``screening``, ``sample``, ``max_points``, ``deform``: a mode) or ``"abstract"``
    (``method``, ``max_primitives``, ``tolerance``, ``resolution``, ``labels``,
    ``max_points``, ``deform``: true or false). Unknown options raise ``ValueError``."""
    return json.dumps({"kind": job, **{k: v for k, v in options.items() if v is not None}})


def run_local(source: Source, out: Union[str, os.PathLike], job: str = "fit", progress: bool = True, **options: Any) -> Dict[str, int]:
    """Run ``job`` on every input not yet in ``out``, on all cores of this machine, appending a
    line per input as it finishes. Returns ``{"total", "skipped", "succeeded", "failed"}``."""
    return json.loads(_native.run_dataset(inputs(source), os.fspath(out), job_spec(job, **options), progress))


def _append_lines(out: str, lines: Iterable[str]) -> None:
    with open(out, "ab+") as f:
        f.seek(0, os.SEEK_END)
        if f.tell() > 0:
            f.seek(-1, os.SEEK_END)
            if f.read(1) != b"\n":
                f.write(b"\n")
        f.write("".join(line + "\n" for line in lines).encode())
        f.flush()


def _process_chunk(paths: List[str], spec: str, threads: int) -> List[str]:
    # Runs in a Ray worker: one task per chunk, so a task amortises Ray's per-task cost over
    # several inputs, on as many threads as the task holds CPUs.
    return _native.process_inputs(paths, spec, threads)


def run_ray(
    source: Source,
    out: Union[str, os.PathLike],
    job: str = "fit",
    *,
    chunk: int = 16,
    max_in_flight: Optional[int] = None,
    num_cpus_per_task: float = 1,
    address: Optional[str] = None,
    progress: bool = True,
    **options: Any,
) -> Dict[str, int]:
    """Run ``job`` on every input not yet in ``out`` as Ray tasks of ``chunk`` inputs each.

    Uses the running Ray cluster (``ray.init`` first, or give ``address``; with neither, a
    local cluster is started). Results are appended by this process as tasks finish, so a
    stopped run resumes; a task that dies records an error line for each of its inputs instead
    of failing the run. ``max_in_flight`` bounds the tasks submitted at once (default: 2 per
    CPU of the cluster), which keeps the driver's memory flat on million-input datasets.
    """
    import ray  # optional dependency: pip install "supershape[ray]"

    if not ray.is_initialized():
        ray.init(address=address, include_dashboard=False, log_to_driver=False)
    out = os.fspath(out)
    spec = job_spec(job, **options)
    _native.process_inputs([], spec)  # refuse bad options here, not in every task
    all_inputs = inputs(source)
    done = finished(out)
    pending = [p for p in all_inputs if p not in done]
    chunks = [pending[k : k + chunk] for k in range(0, len(pending), max(1, chunk))]
    remote = ray.remote(num_cpus=num_cpus_per_task)(_process_chunk)
    threads = max(1, int(num_cpus_per_task))
    limit = max_in_flight or max(1, int(2 * ray.cluster_resources().get("CPU", 1)))

    summary = {"total": len(all_inputs), "skipped": len(all_inputs) - len(pending), "succeeded": 0, "failed": 0}
    in_flight: Dict[Any, List[str]] = {}
    next_chunk = 0
    started = time.monotonic()
    while next_chunk < len(chunks) or in_flight:
        while next_chunk < len(chunks) and len(in_flight) < limit:
            in_flight[remote.remote(chunks[next_chunk], spec, threads)] = chunks[next_chunk]
            next_chunk += 1
        ready, _ = ray.wait(list(in_flight), num_returns=1)
        for ref in ready:
            paths = in_flight.pop(ref)
            try:
                lines = ray.get(ref)
            except Exception as e:  # a worker died or the task failed: record it per input
                reason = " ".join(f"ray task failed: {e}".split())[:200]
                lines = [json.dumps({"file": p, "error": reason}) for p in paths]
            _append_lines(out, lines)
            failed = sum('"error"' in line and json.loads(line).get("error") is not None for line in lines)
            summary["failed"] += failed
            summary["succeeded"] += len(lines) - failed
        if progress:
            n = summary["succeeded"] + summary["failed"]
            rate = n / max(time.monotonic() - started, 1e-9)
            print(f"\r{n}/{len(pending)} inputs ({rate:.1f}/s)", end="", file=sys.stderr, flush=True)
    if progress and pending:
        print(file=sys.stderr)
    return summary
