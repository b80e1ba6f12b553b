"""Record every sample of a lab run to CSV (and Parquet where pandas + pyarrow are importable).

File layout (``<folder>/<name>-<UTC time>-<n>.csv``, created exclusively so two runs never share
a file)::

    # fracpp-lab {"fracpp": "0.1.0", "firmware": "1.0.0", "board_id": 7, ...}
    host_time,device_time_ms,counter,seq,u1_cmd,u2_cmd,applied1,applied2,object0_c,...
    0.000000,1234,57,3,0,0,0,0,22.02,...

The first line is ``# fracpp-lab `` followed by the metadata as one line of JSON; the rest is
plain CSV that any reader accepts with ``comment="#"``. Rows are buffered and written in batches:
every ``batch`` rows they go to the operating system (a host that is killed loses at most the
rows of the batch it was filling), and :meth:`Historian.close` (also on exceptions through the
context manager) writes the rest and syncs the file to the disk (fsync), so a fault or a Ctrl-C
never loses the data recorded so far. The batches are not synced one by one: an fsync can take
tens of milliseconds on a busy disk, which in a real-time loop is a late tick, and against an
emulator at x100 seconds of device time.
"""
from __future__ import annotations

import csv
import datetime
import io
import json
import math
import os
import pathlib
import time

import numpy as np

from .. import _core

__all__ = ["Historian", "load_run", "COLUMNS", "METADATA_PREFIX"]

METADATA_PREFIX = "# fracpp-lab "
COLUMNS = (["host_time", "device_time_ms", "counter", "seq", "u1_cmd", "u2_cmd", "applied1",
            "applied2"]
           + [f"object{i}_c" for i in range(4)] + [f"ambient{i}_c" for i in range(4)]
           + [f"flags{i}" for i in range(4)] + ["fault_bits", "armed", "lease_expired", "tag"])
_INT_COLUMNS = {"device_time_ms", "counter", "seq", "u1_cmd", "u2_cmd", "applied1", "applied2",
                "flags0", "flags1", "flags2", "flags3", "fault_bits", "armed", "lease_expired"}


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (np.floating,)):
        return float(x)
    if isinstance(x, (str, int, float, bool)) or x is None:
        return x
    return repr(x)


def _slug(name):
    keep = "".join(c if c.isalnum() or c in "-_" else "-" for c in str(name))
    return keep.strip("-") or "run"


class Historian:
    """Batched CSV recorder of device samples with a metadata header.

    Parameters
    ----------
    folder : path
        Output folder (created).
    name : str
        File name stem (an experiment name).
    metadata : dict, optional
        Written to the header: firmware, board id, configuration, experiment parameters, ...
        ``fracpp`` (version) and ``start_utc`` are added.
    batch : int
        Rows buffered before a write (>= 1).
    parquet : bool or None
        Also write ``.parquet`` on close: True requires pandas + pyarrow, None writes it when they
        are importable, False never.

    Use as a context manager (``with Historian(...) as h: h.record(sample)``); the file is
    flushed and closed on exit, including on exceptions.
    """

    def __init__(self, folder, name="run", metadata=None, batch=50, parquet=None):
        if int(batch) < 1:
            raise ValueError(f"batch must be >= 1, got {batch}")
        self.batch = int(batch)
        self._parquet = parquet
        if parquet:
            self._parquet_modules()  # fail now, not after the run
        self.folder = pathlib.Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)

        start = datetime.datetime.now(datetime.timezone.utc)
        meta = {"fracpp": _core.version(), "start_utc": start.isoformat(timespec="milliseconds")}
        meta.update(_jsonable(dict(metadata or {})))
        self.metadata = meta
        stem = f"{_slug(name)}-{start.strftime('%Y%m%dT%H%M%S')}"
        for n in range(1, 10000):
            path = self.folder / f"{stem}-{n}.csv"
            try:
                self._file = open(path, "x", newline="", encoding="utf-8")
                break
            except FileExistsError:
                continue
        else:  # pragma: no cover - ten thousand runs in one second
            raise RuntimeError(f"no free file name for {stem} in {self.folder}")
        self.path = path
        self._file.write(METADATA_PREFIX + json.dumps(meta, sort_keys=True) + "\n")
        self._writer = csv.writer(self._file, lineterminator="\n")
        self._writer.writerow(COLUMNS)
        self._file.flush()
        self._rows = []
        self.rows_written = 0
        self._t0 = time.monotonic()
        self.closed = False

    @staticmethod
    def _parquet_modules():
        import pandas  # noqa: F401
        import pyarrow  # noqa: F401

    def record(self, sample, u_cmd=(0, 0), tag="", host_time=None):
        """Buffer one sample (a ``PeltierSample`` or anything with its attributes).

        ``u_cmd`` is what the host asked for; ``applied`` (from the sample) is what the device
        did. ``host_time`` defaults to monotonic seconds since the historian was opened.
        """
        if self.closed:
            raise ValueError(f"historian {self.path} is closed")
        ht = time.monotonic() - self._t0 if host_time is None else float(host_time)
        obj = np.asarray(sample.object_c, dtype=float).reshape(-1)
        amb = np.asarray(sample.ambient_c, dtype=float).reshape(-1)
        flags = tuple(sample.sensor_flags)
        row = ([f"{ht:.6f}", int(sample.device_time_ms), int(sample.counter), int(sample.seq),
                int(u_cmd[0]), int(u_cmd[1]), int(sample.applied[0]), int(sample.applied[1])]
               + [f"{v:.4f}" for v in obj] + [f"{v:.4f}" for v in amb] + [int(f) for f in flags]
               + [int(sample.fault_bits), int(bool(sample.armed)), int(bool(sample.lease_expired)),
                  str(tag)])
        self._rows.append(row)
        if len(self._rows) >= self.batch:
            self.flush()

    def flush(self):
        """Write the buffered rows and hand them to the operating system (they survive the
        host process; :meth:`close` also syncs them to the disk)."""
        if self._rows and not self.closed:
            self._writer.writerows(self._rows)
            self.rows_written += len(self._rows)
            self._rows = []
        if not self.closed:
            self._file.flush()

    def close(self):
        """Flush, sync to the disk (fsync), close, and write the Parquet copy if enabled.
        Returns the CSV path."""
        if self.closed:
            return self.path
        self.flush()
        os.fsync(self._file.fileno())
        self._file.close()
        self.closed = True
        want = self._parquet
        if want is None:
            try:
                self._parquet_modules()
                want = True
            except ImportError:
                want = False
        if want:
            meta, cols = load_run(self.path)
            import pandas as pd

            df = pd.DataFrame(cols)
            df.attrs["fracpp_lab"] = meta
            df.to_parquet(self.path.with_suffix(".parquet"))
        return self.path

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __del__(self):
        try:
            if not self.closed:
                self.close()
        except Exception:  # noqa: BLE001 - interpreter shutdown
            pass


def load_run(path):
    """Read a historian CSV: ``(metadata dict, {column: numpy array})``.

    A record whose last row was cut short (the host died while the operating system wrote a
    batch) ends at the last whole row.

    Raises
    ------
    ValueError
        If the file does not start with the fracpp-lab metadata line.
    """
    path = pathlib.Path(path)
    with open(path, encoding="utf-8", newline="") as f:
        first = f.readline()
        if not first.startswith(METADATA_PREFIX):
            raise ValueError(f"path {path} is not a fracpp lab record (no metadata line)")
        meta = json.loads(first[len(METADATA_PREFIX):])
        text = f.read()
    if text and not text.endswith("\n"):
        # a host killed while the operating system wrote a batch leaves a row cut short: the
        # record ends at the last whole row
        text = text[: text.rfind("\n") + 1]
    rows = list(csv.reader(io.StringIO(text)))
    header, data = (rows[0], rows[1:]) if rows else (list(COLUMNS), [])
    cols = {}
    for k, name in enumerate(header):
        vals = [r[k] for r in data]
        if name == "tag":
            cols[name] = np.array(vals, dtype=object)
        elif name in _INT_COLUMNS:
            cols[name] = np.array([int(v) for v in vals], dtype=np.int64)
        else:
            cols[name] = np.array([float(v) if v not in ("", "nan") else math.nan for v in vals])
    return meta, cols
