"""Sweep chunks as Dask tasks: a local cluster with no set-up, or a running dask.distributed cluster.

:func:`connect` gives a ``dask.distributed.Client``: to the scheduler at an address (a cluster
started by ``dask scheduler``/``dask worker``, dask-jobqueue or Kubernetes, as it is), or to a
:class:`~dask.distributed.LocalCluster` of N worker processes on this machine. :func:`run_chunks`
submits one task a chunk (:func:`lssa.design.sweep.compute_part`: the spec goes with the task, no
file), each keyed by the chunk's hash, retried when it fails or its worker is lost; the client
writes each part as it arrives, so the workers need no file system shared with it, and a finished
chunk is on disk, never computed again (:func:`lssa.design.sweep.run_sweep` skips the parts that
are there). Nothing is imported from Dask until one of these runs (the ``design`` extra).
"""

from __future__ import annotations

import os
import uuid

from ..errors import InputError

__all__ = ["connect", "close", "run_chunks", "RETRIES"]

#: Times a failed task is run again (a lost worker, a failed chunk) before the sweep fails.
RETRIES = 2


def _distributed():
    try:
        import distributed
    except ModuleNotFoundError:
        raise InputError("running on Dask needs dask.distributed: pip install 'lssa[design]'") from None
    return distributed


def connect(scheduler: str | None = None, workers: int | None = None, *, processes: bool = True):
    """A Dask client: to `scheduler` (an address), or to a new local cluster of `workers` processes.

    Parameters
    ----------
    scheduler : str, optional
        The address of a running scheduler (``tcp://host:8786``).
    workers : int, optional
        Workers of a local cluster (one thread each); default 2 when no scheduler is given.
    processes : bool
        Local workers as processes (True) or threads of this process (tests).

    Raises
    ------
    InputError
        If dask.distributed is not installed, the scheduler cannot be reached, or `workers` < 1.
    """
    distributed = _distributed()
    if scheduler:
        try:
            return distributed.Client(scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(f"cannot reach the Dask scheduler ({exc})", where=scheduler) from None
    workers = 2 if workers is None else workers
    if isinstance(workers, bool) or int(workers) != workers or workers < 1:
        raise InputError(f"--workers {workers!r}: must be a whole number >= 1")
    cluster = distributed.LocalCluster(
        n_workers=int(workers), threads_per_worker=1, processes=processes, dashboard_address=None
    )
    client = distributed.Client(cluster)
    client._lssa_cluster = cluster  # closed with the client by close()
    return client


def close(client) -> None:
    """Close `client`, and the local cluster :func:`connect` made for it."""
    cluster = getattr(client, "_lssa_cluster", None)
    client.close()
    if cluster is not None:
        cluster.close()


def run_chunks(
    client,
    space,
    total: int,
    work,
    todo,
    names,
    directory: str | os.PathLike,
    progress=None,
    *,
    task,
    write,
    retries: int = RETRIES,
) -> None:
    """Run chunks `todo` (indices into `work`, their part names in `names`) as tasks on `client`.

    Each part is written by the client as its task finishes (so an interruption keeps every part
    written so far); a task that fails is run again up to `retries` times, then its error is raised.

    Parameters
    ----------
    client : dask.distributed.Client
    space : DesignSpace
    total : int
        Designs in the sweep.
    work : list of (int, int)
        Rows of each chunk.
    todo : list of int
        The chunks to compute.
    names : list of str
        Each chunk's part file name (its key inside).
    directory : path-like
        The dataset.
    progress : callable, optional
        Called with the rows of each finished chunk.
    task : callable
        What a task runs, ``task(space, total, start, stop) -> table`` (the sweep's
        :func:`lssa.design.sweep.compute_part`).
    write : callable
        How the client writes a finished task's table, ``write(table, directory, name)`` (the
        sweep's :func:`lssa.design.sweep.write_part`). Both are given, not imported: this module
        knows nothing of the sweep (no import cycle).
    """
    distributed = _distributed()
    remote = client.scatter(space, broadcast=True, hash=False)  # a key of its own: never shared, never lost
    futures = {}
    run = uuid.uuid4().hex[:8]  # this run's tasks apart from a cancelled run's of the same chunks
    for i in todo:
        a, b = work[i]
        future = client.submit(
            task, remote, total, a, b, key=f"lssa-sweep-{names[i][:-8]}-{run}", retries=retries, pure=False
        )
        futures[future] = i
    try:
        for future in distributed.as_completed(futures):
            i = futures[future]
            table = future.result()  # the task's error, once its retries are spent
            write(table, directory, names[i])
            future.release()
            if progress is not None:
                progress(work[i][1] - work[i][0])
    finally:
        client.cancel(list(futures))
