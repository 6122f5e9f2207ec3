"""The store folder of a sweep: one file per point, named by everything that changes it.

A point's file name is a hash of its key (:func:`point_key`: parameters, effective
run settings, residual backend, osmofilm version), so a restarted sweep finds the
points it has already run (:func:`needs_run`; those that failed for a passing cause,
:data:`TRANSIENT`, it runs again), and a lock (:func:`lock_store`) keeps two sweeps
from writing into one folder at once (the workers end with their sweep, so a lock
freed by a killed sweep leaves no point computing).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import xarray as xr

from ... import version
from ...model.parameters import Parameters
from .settings import SweepSettings

__all__ = [
    "point_key",
    "point_name",
    "versions",
    "needs_run",
    "lock_store",
    "INTERRUPTED",
    "TRANSIENT",
]

#: Statuses of points that did not fail by themselves (killed from outside): a
#: restarted sweep runs them again.
INTERRUPTED = ("killed", "interrupted")
#: Statuses of points whose cause passes (:data:`INTERRUPTED`; 'timeout': over the
#: per-point time limit; 'write_failed': the point's file could not be written, e.g. a
#: full disk; 'worker_died': a dask worker died under it): a plain rerun runs them
#: again, without ``retry_failed``.  Their ``error`` says the cause.
TRANSIENT = INTERRUPTED + ("timeout", "write_failed", "worker_died")


def point_key(params: Parameters, settings: SweepSettings) -> dict:
    """Everything that changes the result of a point: all parameters, all run,
    solver (with the residual backend actually used) and regrid settings, and the
    osmofilm version.

    Parameters
    ----------
    params : Parameters
        The point's parameters.
    settings : SweepSettings
        The sweep's run settings.

    Returns
    -------
    dict
        ``{"params": Parameters.as_dict(), "settings": SweepSettings.effective(),
        "osmofilm_version": str}``; JSON-serialisable.

    Examples
    --------
    >>> from osmofilm.study.sweeps.store import point_key
    >>> key = point_key(osmofilm.Parameters(softness=1e2), osmofilm.SweepSettings())
    >>> sorted(key)
    ['osmofilm_version', 'params', 'settings']
    >>> key["params"]["softness"], key["settings"]["t_end"]
    (100.0, 40000000.0)
    >>> key["settings"]["residual_backend"] in ("numpy", "numba")
    True
    """

    return {
        "params": params.as_dict(),
        "settings": settings.effective(),
        "osmofilm_version": version.__version__,
    }


def point_name(params: Parameters, settings: SweepSettings) -> str:
    """File name of a point: a hash of :func:`point_key`.

    Parameters
    ----------
    params : Parameters
        The point's parameters.
    settings : SweepSettings
        The sweep's run settings.

    Returns
    -------
    str
        ``"point-<16 hex digits>.nc"``: equal for equal parameters, settings,
        residual backend and osmofilm version, so that a restarted sweep finds
        the points it has already run.

    Examples
    --------
    >>> from osmofilm.study.sweeps.store import point_name
    >>> settings = osmofilm.SweepSettings()
    >>> name = point_name(osmofilm.Parameters(softness=1e2), settings)
    >>> name.startswith("point-"), name.endswith(".nc"), len(name)
    (True, True, 25)
    >>> name == point_name(osmofilm.Parameters(softness=1e2), settings)
    True
    >>> name == point_name(osmofilm.Parameters(softness=1e3), settings)
    False
    """
    key = json.dumps(point_key(params, settings), sort_keys=True)
    return "point-" + hashlib.sha1(key.encode()).hexdigest()[:16] + ".nc"


def versions(backend: str | None = None) -> dict[str, str]:
    """Versions of the software a point ran with (numba only if it ran the residual).

    Parameters
    ----------
    backend : {'numpy', 'numba'}, optional
        The residual backend the point used; 'numba' adds numba's version.

    Returns
    -------
    dict
        ``{"osmofilm", "numpy", "scikit_sundae", "xarray"[, "numba"]: version
        string}`` (stored as ``version_*`` attributes of every point).

    Examples
    --------
    >>> from osmofilm.study.sweeps.store import versions
    >>> found = versions()
    >>> sorted(found)
    ['numpy', 'osmofilm', 'scikit_sundae', 'xarray']
    >>> found["osmofilm"] == osmofilm.__version__
    True
    """
    from importlib import metadata

    out = {"osmofilm": version.__version__, "numpy": np.__version__}
    for name, dist in (("scikit_sundae", "scikit-sundae"), ("xarray", "xarray")):
        try:
            out[name] = metadata.version(dist)
        except metadata.PackageNotFoundError:  # pragma: no cover
            out[name] = "unknown"
    if backend == "numba":
        import numba

        out["numba"] = numba.__version__
    return out


def needs_run(path: Path, retry_failed: bool = False) -> bool:
    """Whether the point stored at ``path`` must run (again).

    Parameters
    ----------
    path : pathlib.Path
        The point's file in the store (:func:`point_name`).
    retry_failed : bool
        Also run points whose stored record says they failed.

    Returns
    -------
    bool
        True if there is no readable file, the point failed for a passing cause
        (:data:`TRANSIENT`: killed or interrupted from outside, over the time
        limit, its file not written, its dask worker died), or it failed and
        ``retry_failed``.

    Examples
    --------
    >>> from pathlib import Path
    >>> import xarray as xr
    >>> from osmofilm.study.sweeps.store import needs_run
    >>> needs_run(Path("point-missing.nc"))
    True
    >>> xr.Dataset(attrs={"regime": "failed", "status": "crashed"}).to_netcdf("point-a.nc")
    >>> needs_run(Path("point-a.nc")), needs_run(Path("point-a.nc"), retry_failed=True)
    (False, True)
    >>> xr.Dataset(attrs={"regime": "failed", "status": "timeout"}).to_netcdf("point-b.nc")
    >>> needs_run(Path("point-b.nc"))  # a passing cause: run again
    True
    """
    if not path.exists():
        return True
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            failed = ds.attrs.get("regime") == "failed"
            transient = ds.attrs.get("status") in TRANSIENT
    except Exception:
        return True  # an unreadable file is as good as none
    return transient or (failed and retry_failed)


def lock_store(store: Path):
    """An exclusive lock on ``store`` (the file ``store/.lock``), taken at once or not at all.

    A second sweep into the same folder fails at once instead of mixing its
    points with the running one's.

    Parameters
    ----------
    store : pathlib.Path
        The store folder (it must exist).

    Returns
    -------
    filelock.FileLock
        The acquired lock; ``release()`` it when the sweep ends.

    Raises
    ------
    ValueError
        The store is locked by another sweep.

    Examples
    --------
    >>> from pathlib import Path
    >>> from osmofilm.study.sweeps.store import lock_store
    >>> lock = lock_store(Path("."))
    >>> try:
    ...     lock_store(Path("."))
    ... except ValueError as exc:
    ...     print(str(exc).split(" (")[0])
    the sweep store . is in use by another sweep
    >>> lock.release()
    """
    from filelock import FileLock, Timeout

    lock = FileLock(str(store / ".lock"))
    try:
        lock.acquire(timeout=0)
    except Timeout:
        raise ValueError(
            f"the sweep store {store} is in use by another sweep (lock "
            f"{store / '.lock'}); wait for it to finish or give another "
            f"store"
        ) from None
    return lock
