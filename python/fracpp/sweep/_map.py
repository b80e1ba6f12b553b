"""The engine of :mod:`fracpp.sweep`: :func:`map`, its result, seeds, checkpoints and the local
cluster (the ready studies in :mod:`fracpp.sweep.studies` build on it)."""
import contextlib
import csv
import hashlib
import importlib.util
import itertools
import json
import math
import os
import sys
from collections.abc import Iterable, Mapping

import numpy as np

try:
    import distributed
except ImportError as exc:  # pragma: no cover
    raise ImportError("fracpp.sweep needs dask.distributed: pip install 'fracpp[distributed]'") from exc

try:
    import pandas as _pd
except ImportError:  # pragma: no cover
    _pd = None

# Parquet checkpoints need pyarrow (through pandas); found, not imported, here.
_HAS_PYARROW = importlib.util.find_spec("pyarrow") is not None

try:
    from tqdm.auto import tqdm as _tqdm
except ImportError:
    _tqdm = None

__all__ = ["map", "cases_of", "case_rng", "local_cluster", "SweepResult"]

_MANIFEST = "manifest.json"


def cases_of(cases):
    """The list of cases (dicts of parameters) that :func:`map` evaluates, in its order.

    Parameters
    ----------
    cases : dict of sequences, or iterable of dicts
        A dict of axes gives their Cartesian product in row-major order: the first axis varies
        slowest and the last fastest (``itertools.product`` over the values in the dict's order,
        the order of ``numpy.meshgrid(..., indexing="ij")`` raveled). An iterable of dicts is taken
        as it is.

    Returns
    -------
    list of dict

    Raises
    ------
    ValueError
        If ``cases`` is empty, an axis is empty or not a sequence, or an item is not a dict.
    """
    if isinstance(cases, Mapping):
        if not cases:
            raise ValueError("cases must have at least one axis, got an empty dict")
        axes = {}
        for name, values in cases.items():
            if not isinstance(name, str):
                raise ValueError(f"cases: axis names must be strings, got {name!r}")
            if isinstance(values, (str, bytes)) or not isinstance(values, Iterable):
                raise ValueError(f"cases: axis {name!r} must be a sequence of values, got {values!r}")
            values = list(values.tolist() if isinstance(values, np.ndarray) else values)
            if not values:
                raise ValueError(f"cases: axis {name!r} is empty")
            axes[name] = values
        return [dict(zip(axes, combo)) for combo in itertools.product(*axes.values())]
    if isinstance(cases, (str, bytes)) or not isinstance(cases, Iterable):
        raise ValueError(f"cases must be a dict of axes or an iterable of dicts, got {type(cases).__name__}")
    out = []
    for i, case in enumerate(cases):
        if not isinstance(case, Mapping):
            raise ValueError(f"cases: item {i} must be a dict of parameters, got {type(case).__name__}")
        out.append(dict(case))
    if not out:
        raise ValueError("cases is empty: give at least one case")
    return out


def case_rng(seed, index):
    """The random generator of case ``index`` of a study with root seed ``seed``.

    ``numpy.random.default_rng(SeedSequence(seed, spawn_key=(index,)))``: the same stream as
    ``SeedSequence(seed).spawn(n)[index]``, independent of the other cases and of how the study
    is split over workers and chunks.
    """
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(int(index),)))


def _evaluate(fn, case, index, seed):
    """(ok, error, value) of one case; an exception becomes a failed case with its message."""
    try:
        value = fn(**case) if seed is None else fn(**case, rng=case_rng(seed, index))
        return True, "", _normalize(value)
    except Exception as exc:  # noqa: BLE001: a failing case is a row, whatever it raised
        return False, f"{type(exc).__name__}: {exc}", None


def _normalize(value):
    """A scalar, a dict of scalars or an ndarray, as the table stores it."""
    if isinstance(value, Mapping):
        return {str(k): _normalize(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return value.item() if value.ndim == 0 else value
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (bool, int, float, complex, str)) or value is None:
        return value
    if isinstance(value, (list, tuple)):
        return np.asarray(value)
    raise TypeError(f"fn must return a scalar, a dict of scalars or an ndarray, got {type(value).__name__}")


def _run_chunk(fn, cases, start, seed):
    """The task of one chunk: the (ok, error, value) of cases start, start + 1, ..."""
    return [_evaluate(fn, case, start + k, seed) for k, case in enumerate(cases)]


def _encode(value):
    if isinstance(value, np.ndarray):
        return {"__ndarray__": value.tolist(), "dtype": value.dtype.str, "shape": list(value.shape)}
    if isinstance(value, complex):
        return {"__complex__": [value.real, value.imag]}
    if isinstance(value, dict):
        return {"__dict__": {k: _encode(v) for k, v in value.items()}}
    return value


def _decode(obj):
    if isinstance(obj, dict):
        if "__ndarray__" in obj:
            return np.asarray(obj["__ndarray__"], dtype=np.dtype(obj["dtype"])).reshape(obj["shape"])
        if "__complex__" in obj:
            return complex(*obj["__complex__"])
        return {k: _decode(v) for k, v in obj["__dict__"].items()}
    return obj


def _parquet():
    """Checkpoints are written as Parquet when pandas and pyarrow are both installed."""
    return _pd is not None and _HAS_PYARROW


class _Checkpoint:
    """A folder of finished chunks and a manifest naming the study (number of cases, chunk size,
    a hash of the cases and the seed).

    A chunk is ``chunk_<k>.parquet`` when pandas and pyarrow are installed, ``chunk_<k>.csv``
    otherwise, with the columns case, ok, error and value (as JSON). Either format is read back,
    so a study started without pyarrow resumes with it and the other way round. Floats are
    written by ``json`` as their shortest round-trip repr, so a chunk read back is bit-identical
    to the one computed.
    """

    def __init__(self, folder, fingerprint):
        self.folder = os.fspath(folder)
        os.makedirs(self.folder, exist_ok=True)
        path = os.path.join(self.folder, _MANIFEST)
        if os.path.exists(path):
            with open(path) as f:
                stored = json.load(f)
            if stored != fingerprint:
                raise ValueError(f"checkpoint {self.folder!r} holds another study ({stored}); "
                                 f"this one is {fingerprint}: use another folder")
        else:
            with open(path, "w") as f:
                json.dump(fingerprint, f)

    def _path(self, k, ext):
        return os.path.join(self.folder, f"chunk_{k:06d}.{ext}")

    def load(self, k):
        path = self._path(k, "parquet")
        if os.path.exists(path) and _parquet():
            df = _pd.read_parquet(path, engine="pyarrow")
            return [(bool(ok), str(error), _decode(json.loads(value)))
                    for ok, error, value in zip(df["ok"], df["error"], df["value"])]
        path = self._path(k, "csv")
        if not os.path.exists(path):
            return None
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        return [(row["ok"] == "1", row["error"], _decode(json.loads(row["value"]))) for row in rows]

    def save(self, k, start, rows):
        if _parquet():
            path = self._path(k, "parquet")
            df = _pd.DataFrame({"case": [start + j for j in range(len(rows))],
                                "ok": [bool(ok) for ok, _, _ in rows],
                                "error": [error for _, error, _ in rows],
                                "value": [json.dumps(_encode(value)) for _, _, value in rows]})
            df.to_parquet(path + ".part", engine="pyarrow", index=False)
        else:
            path = self._path(k, "csv")
            with open(path + ".part", "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["case", "ok", "error", "value"])
                for j, (ok, error, value) in enumerate(rows):
                    w.writerow([start + j, int(ok), error, json.dumps(_encode(value))])
        os.replace(path + ".part", path)


def _fingerprint(cases, chunk, seed):
    text = json.dumps([[(k, repr(v)) for k, v in case.items()] for case in cases])
    return {"cases": len(cases), "chunk": chunk, "seed": None if seed is None else repr(seed),
            "sha256": hashlib.sha256(text.encode()).hexdigest()}


@contextlib.contextmanager
def local_cluster(n_workers=None, threads_per_worker=1, processes=False, dashboard_address=":0"):
    """A ``distributed.LocalCluster`` and its ``Client``, closed on exit.

    Parameters
    ----------
    n_workers : int, optional
        Default: ``os.cpu_count()``.
    threads_per_worker : int, optional
    processes : bool, optional
        False (default): workers are threads of this process, which scale with fracpp's C++
        calls since its bindings release the GIL; True for computations that hold it (Python).
    dashboard_address : str, optional
        ``":0"`` (default) serves the dashboard (when bokeh is installed) on a free port, so that
        several clusters on one machine do not compete for 8787.

    Yields
    ------
    distributed.Client
    """
    if n_workers is None:
        n_workers = os.cpu_count() or 1
    if not isinstance(n_workers, int) or isinstance(n_workers, bool) or n_workers < 1:
        raise ValueError(f"n_workers must be a positive integer, got {n_workers!r}")
    if not isinstance(threads_per_worker, int) or isinstance(threads_per_worker, bool) or threads_per_worker < 1:
        raise ValueError(f"threads_per_worker must be a positive integer, got {threads_per_worker!r}")
    cluster = distributed.LocalCluster(n_workers=n_workers, threads_per_worker=threads_per_worker,
                                       processes=processes, dashboard_address=dashboard_address)
    try:
        client = distributed.Client(cluster)
        try:
            yield client
        finally:
            client.close()
    finally:
        cluster.close()


def _nthreads(client):
    return max(1, sum(client.nthreads().values()))


def _run(fn, cases, client, chunk, seed, progress, checkpoint):
    n = len(cases)
    if chunk is None:
        chunk = max(1, math.ceil(n / (4 * _nthreads(client))))
    starts = list(range(0, n, chunk))
    store = None if checkpoint is None else _Checkpoint(checkpoint, _fingerprint(cases, chunk, seed))
    rows = [None] * len(starts)
    if store is not None:
        for k in range(len(starts)):
            rows[k] = store.load(k)
    todo = [k for k, r in enumerate(rows) if r is None]
    if progress and client.dashboard_link:
        print(f"fracpp.sweep: dashboard {client.dashboard_link}", file=sys.stderr)
    futures = {client.submit(_run_chunk, fn, cases[starts[k]:starts[k] + chunk], starts[k], seed, pure=False): k
               for k in todo}
    bar = _tqdm(total=len(starts), initial=len(starts) - len(todo), unit="chunk", desc="fracpp.sweep",
                disable=not progress) if _tqdm is not None else None
    try:
        for fut in distributed.as_completed(list(futures)):
            k = futures[fut]
            rows[k] = fut.result()
            if store is not None:
                store.save(k, starts[k], rows[k])
            if bar is not None:
                bar.update(1)
            elif progress:
                done = sum(r is not None for r in rows)
                print(f"\rfracpp.sweep: {done}/{len(starts)} chunks", end="", file=sys.stderr)
    finally:
        if bar is not None:
            bar.close()
        elif progress and todo:
            print(file=sys.stderr)
        client.cancel(list(futures))
    flat = [r for chunk_rows in rows for r in chunk_rows]
    return SweepResult(cases, flat, chunk=chunk, computed=len(todo), loaded=len(starts) - len(todo))


def map(fn, cases, client=None, address=None, chunk=None, seed=None, progress=True, checkpoint=None,
        processes=False):
    """Evaluate ``fn`` over a grid or a list of cases on a Dask cluster.

    Parameters
    ----------
    fn : callable
        Called as ``fn(**case)``, or ``fn(**case, rng=rng)`` when ``seed`` is given, with ``rng``
        the case's own ``numpy.random.Generator`` (see :func:`case_rng`). Returns a scalar, a dict
        of scalars (one column each) or an ndarray (one column of arrays). An exception raised by
        ``fn`` makes that case a failed row (``ok`` False, ``error`` the exception's type and
        message); the other cases go on. ``fn`` must be picklable to run on a remote cluster.
    cases : dict of sequences, or iterable of dicts
        A dict of axes gives their Cartesian product, first axis slowest (see :func:`cases_of`).
    client : distributed.Client, optional
        Run on this client's cluster.
    address : str, optional
        Connect to the scheduler at this address (``"tcp://host:8786"``), closed at the end.
    chunk : int, optional
        Cases per task. Default: about four tasks per worker thread (with ``checkpoint``, the chunk
        size is part of the study: a resume must use the same one, which a default on another
        cluster may not be, so give it explicitly there).
    seed : int or sequence of int, optional
        Root seed: case ``i`` gets ``SeedSequence(seed, spawn_key=(i,))``, whatever the workers.
    progress : bool, optional
        A progress bar over chunks (tqdm when installed, else a line on stderr) and the dashboard
        link; False prints nothing.
    checkpoint : str or path, optional
        Folder of finished chunks (Parquet when pandas and pyarrow are installed, CSV otherwise;
        see ``_Checkpoint``): chunks already there are read, not computed, so an interrupted
        study resumes; a folder of another study raises ValueError.
    processes : bool, optional
        For the local cluster started without ``client``/``address``: worker processes instead of
        threads (for computations that hold the GIL).

    Returns
    -------
    SweepResult
        ``.table`` (pandas DataFrame: parameters, outputs, ``ok``, ``error``; one row per case in
        the order of ``cases``; a numpy record array when pandas is absent), ``.to_numpy()``.

    Raises
    ------
    ValueError
        For a non-callable ``fn``, empty ``cases``, both ``client`` and ``address``, a chunk that
        is not a positive integer, a checkpoint folder of another study.
    """
    if not callable(fn):
        raise ValueError(f"fn must be callable, got {type(fn).__name__}")
    if client is not None and address is not None:
        raise ValueError("give client or address, not both")
    if address is not None and not isinstance(address, str):
        raise ValueError(f"address must be a string such as 'tcp://host:8786', got {address!r}")
    if client is not None and not isinstance(client, distributed.Client):
        raise ValueError(f"client must be a distributed.Client, got {type(client).__name__}")
    if chunk is not None and (not isinstance(chunk, (int, np.integer)) or isinstance(chunk, bool) or chunk < 1):
        raise ValueError(f"chunk must be a positive integer, got {chunk!r}")
    if seed is not None:
        try:
            np.random.SeedSequence(seed)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"seed must be a non-negative integer or a sequence of them, got {seed!r}") from exc
    case_list = cases_of(cases)
    chunk = None if chunk is None else int(chunk)
    if client is not None:
        return _run(fn, case_list, client, chunk, seed, progress, checkpoint)
    if address is not None:
        with distributed.Client(address) as own:
            return _run(fn, case_list, own, chunk, seed, progress, checkpoint)
    with local_cluster(processes=processes) as own:
        return _run(fn, case_list, own, chunk, seed, progress, checkpoint)


class SweepResult:
    """The outcome of :func:`map`: one row per case, failed cases included.

    Attributes
    ----------
    cases : list of dict
        The cases, in order.
    values : list
        What ``fn`` returned for each case (None where it failed).
    ok : ndarray of bool
    errors : list of str
        ``"Type: message"`` of a failed case, ``""`` otherwise.
    chunk : int
        Cases per task.
    computed, loaded : int
        Chunks computed by this call and read from the checkpoint.
    """

    def __init__(self, cases, rows, chunk, computed, loaded):
        self.cases = cases
        self.ok = np.array([r[0] for r in rows], dtype=bool)
        self.errors = [r[1] for r in rows]
        self.values = [r[2] for r in rows]
        self.chunk = chunk
        self.computed = computed
        self.loaded = loaded

    def __len__(self):
        return len(self.cases)

    def _columns(self):
        """Ordered (name, list of values) of parameters, outputs, ok and error."""
        params = {}
        for case in self.cases:
            for k in case:
                params.setdefault(k, None)
        cols = {k: [case.get(k) for case in self.cases] for k in params}
        done = [v for v, ok in zip(self.values, self.ok) if ok]
        if done and all(isinstance(v, dict) for v in done):
            keys = {}
            for v in done:
                for k in v:
                    keys.setdefault(k, None)
            outputs = {k: [v.get(k) if isinstance(v, dict) else None for v in self.values] for k in keys}
        else:
            outputs = {"value": list(self.values)}
        for name, vals in outputs.items():
            if name in cols or name in ("ok", "error"):
                name = f"out_{name}"
            cols[name] = _fill(vals)
        cols["ok"] = self.ok.tolist()
        cols["error"] = list(self.errors)
        return cols

    @property
    def table(self):
        """pandas DataFrame, one row per case (index: the case number); without pandas, the
        record array of :meth:`to_numpy`."""
        if _pd is None:
            return self.to_numpy()
        cols = self._columns()
        df = _pd.DataFrame({k: _pd.Series(v, dtype=object) if _is_object(v) else v for k, v in cols.items()})
        df.index.name = "case"
        return df

    def to_numpy(self):
        """The table as a numpy record array (array outputs in object fields)."""
        cols = self._columns()
        arrays = [np.array(v, dtype=object) if _is_object(v) else np.asarray(v) for v in cols.values()]
        return np.rec.fromarrays(arrays, names=list(cols))

    def __repr__(self):
        return f"SweepResult({len(self)} cases, {int(self.ok.sum())} ok, {int((~self.ok).sum())} failed)"


def _fill(vals):
    """Failed cases' outputs: NaN in a numeric column, None in another."""
    present = [v for v in vals if v is not None]
    numeric = present and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present)
    return [(math.nan if numeric else None) if v is None else v for v in vals]


def _is_object(vals):
    return any(isinstance(v, (np.ndarray, dict)) for v in vals)
