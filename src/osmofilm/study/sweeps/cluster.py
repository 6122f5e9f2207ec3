"""Jobs on a ``dask.distributed`` cluster (the 'dask' extra)."""

from __future__ import annotations

from typing import Callable, Hashable, Iterable

__all__ = ["run_on_cluster"]


def run_on_cluster(
    client, target: Callable, jobs: Iterable[tuple[Hashable, tuple]], ended: Callable
) -> None:
    """Run ``target(*args)`` for every ``(key, args)`` of ``jobs`` as a task on a cluster.

    Results come back to this process (``ended`` writes them, so the workers
    need no shared disk), in the order the tasks finish.

    Parameters
    ----------
    client : dask.distributed.Client or str
        The cluster, or a scheduler address (a client is then opened and closed
        here).
    target : callable
        The task; it must be picklable.
    jobs : iterable of (key, tuple)
        A key for ``ended`` and the arguments of ``target``.
    ended : callable
        ``ended(key, result, error)`` for every finished task: ``error`` is the
        exception the task raised (``result`` is then None), else None.

    Raises
    ------
    ImportError
        dask.distributed is not installed.

    Notes
    -----
    Interrupted (Ctrl-C), the sweep's pending and running tasks are cancelled.

    Examples
    --------
    >>> import distributed
    >>> from osmofilm.study.sweeps.cluster import run_on_cluster
    >>> out = {}
    >>> with distributed.LocalCluster(n_workers=1, processes=False,
    ...                               dashboard_address=None) as cluster, \\
    ...      distributed.Client(cluster) as client:
    ...     run_on_cluster(client, pow, [("a", (2, 10)), ("b", (2, "x"))],
    ...                    lambda key, result, error: out.update({key: result or error}))
    >>> out["a"], type(out["b"]).__name__
    (1024, 'TypeError')
    """
    try:
        from dask.distributed import Client, as_completed
    except ImportError as exc:  # pragma: no cover - optional extra
        raise ImportError(
            "running a sweep on a cluster needs the 'dask' extra: pip install 'osmofilm[dask]'"
        ) from exc

    own = isinstance(client, str)
    if own:
        client = Client(client)
    futures = {client.submit(target, *args, pure=False): key for key, args in jobs}
    try:
        for future in as_completed(futures):
            try:
                result, error = future.result(), None
            except Exception as exc:
                result, error = None, exc
            ended(futures[future], result, error)
    except KeyboardInterrupt:
        client.cancel(list(futures))  # pending and running tasks of this sweep
        raise
    finally:
        if own:
            client.close()
