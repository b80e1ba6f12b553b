"""fracpp.sweep.map on a LocalCluster of 2 thread workers started and closed here."""
import os
import subprocess
import sys

import distributed
import numpy as np
import pandas as pd
import pytest

import fracpp
import fracpp.sweep as sweep
from fracpp.sweep import _map

T_GRID = np.linspace(0.0, 5.0, 201)
GRID = {"K": [0.5, 2.0], "T": [1.0, 3.0], "alpha": [0.5, 0.8, 1.2]}


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=":0") as cluster, distributed.Client(cluster) as c:
        yield c


def step_metrics(K, T, alpha):
    """Step response of K / (T s^alpha + 1) (a C++ computation): final value and IAE to K."""
    y = fracpp.step_response(fracpp.Fotf([K], [0.0], [T, 1.0], [alpha, 0.0]), T_GRID).outputs
    return {"y_end": float(y[-1]), "iae": float(np.abs(K - y).sum() * (T_GRID[1] - T_GRID[0]))}


def ml_value(alpha, x):
    """E_alpha(-x): ValueError for alpha outside (0, 2]."""
    return float(fracpp.mittag_leffler(-x, alpha))


def noisy(x, rng):
    return x + rng.standard_normal(3)


def test_grid_on_two_workers_is_bit_identical_to_the_serial_loop(client):
    res = sweep.map(step_metrics, GRID, client=client, chunk=2, progress=False)
    # The product order, first axis slowest, rebuilt independently with meshgrid.
    K, T, a = (m.ravel() for m in np.meshgrid(*GRID.values(), indexing="ij"))
    serial = [step_metrics(k, t, al) for k, t, al in zip(K, T, a)]
    df = res.table
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == ["K", "T", "alpha", "y_end", "iae", "ok", "error"]
    assert len(df) == 12 and df["ok"].all() and (df["error"] == "").all()
    np.testing.assert_array_equal(df[["K", "T", "alpha"]].to_numpy(), np.column_stack([K, T, a]))
    np.testing.assert_array_equal(df["y_end"].to_numpy(), [s["y_end"] for s in serial])
    np.testing.assert_array_equal(df["iae"].to_numpy(), [s["iae"] for s in serial])
    rec = res.to_numpy()
    np.testing.assert_array_equal(rec["iae"], df["iae"].to_numpy())
    assert rec["ok"].all()


def test_record_array_without_pandas(client, monkeypatch):
    res = sweep.map(ml_value, {"alpha": [1.0, 2.5], "x": [0.0, 1.0]}, client=client, progress=False)
    monkeypatch.setattr(_map, "_pd", None)
    rec = res.table
    assert isinstance(rec, np.recarray) and rec.dtype.names == ("alpha", "x", "value", "ok", "error")
    np.testing.assert_array_equal(rec["ok"], [True, True, False, False])
    np.testing.assert_allclose(rec["value"][:2], [1.0, np.exp(-1.0)], rtol=1e-14)
    assert np.isnan(rec["value"][2:]).all() and rec["error"][3].startswith("ValueError: ")


def test_integer_order_case_matches_the_closed_form(client):
    res = sweep.map(step_metrics, [{"K": 2.0, "T": 3.0, "alpha": 1.0}], client=client, progress=False)
    y_end = 2.0 * (1.0 - np.exp(-T_GRID[-1] / 3.0))
    assert res.table["y_end"].iloc[0] == pytest.approx(y_end, rel=1e-7)


def test_array_outputs_and_list_of_cases(client):
    cases = [{"alpha": 0.5, "K": 1.0, "T": 2.0}, {"alpha": 0.9, "K": 3.0, "T": 1.0}]

    def response(K, T, alpha):
        return fracpp.step_response(fracpp.Fotf([K], [0.0], [T, 1.0], [alpha, 0.0]), T_GRID).outputs

    res = sweep.map(response, cases, client=client, progress=False)
    assert list(res.table.columns) == ["alpha", "K", "T", "value", "ok", "error"]
    for got, case in zip(res.table["value"], cases):
        np.testing.assert_array_equal(got, response(**case))


def test_a_failing_case_is_a_row_with_its_message(client):
    res = sweep.map(ml_value, {"alpha": [0.5, 2.5, 1.0], "x": [0.0, 1.0]}, client=client, chunk=4,
                    progress=False)
    df = res.table
    assert len(df) == 6
    bad = df["alpha"] == 2.5
    assert (~df.loc[bad, "ok"]).all() and df.loc[~bad, "ok"].all()
    for msg in df.loc[bad, "error"]:
        assert msg.startswith("ValueError: ") and "alpha" in msg
    assert df.loc[bad, "value"].isna().all()
    # E_1(-x) = exp(-x) and E_alpha(0) = 1 (closed forms).
    ok = df[~bad]
    np.testing.assert_allclose(ok.loc[ok["alpha"] == 1.0, "value"], np.exp(-np.array([0.0, 1.0])), rtol=1e-13)
    np.testing.assert_array_equal(ok.loc[ok["x"] == 0.0, "value"], [1.0, 1.0])


@pytest.mark.parametrize("fmt", ["parquet", "csv"])
def test_checkpoint_resume_gives_the_uninterrupted_table(client, tmp_path, monkeypatch, fmt):
    # Parquet with pandas and pyarrow (both in the test extra), CSV with pandas hidden.
    grid = {"alpha": [0.4, 0.6, 0.8, 1.0, 1.2], "x": [0.5, 2.0, 8.0]}
    full = sweep.map(ml_value, grid, client=client, chunk=2, progress=False,
                     checkpoint=tmp_path / "full").table

    def run(fn, folder):
        with monkeypatch.context() as m:
            if fmt == "csv":
                m.setattr(_map, "_pd", None)
            return sweep.map(fn, grid, client=client, chunk=2, progress=False, checkpoint=folder)

    # Ctrl-C reaches the client after 3 chunks are saved.
    save = _map._Checkpoint.save
    saves = []

    def interrupting_save(self, k, start, rows):
        if len(saves) == 3:
            raise KeyboardInterrupt
        saves.append(k)
        save(self, k, start, rows)

    folder = tmp_path / "resumed"
    monkeypatch.setattr(_map._Checkpoint, "save", interrupting_save)
    with pytest.raises(KeyboardInterrupt):
        run(ml_value, folder)
    monkeypatch.setattr(_map._Checkpoint, "save", save)
    chunks = [f for f in os.listdir(folder) if f.startswith("chunk_")]
    assert len(chunks) == 3 and all(f.endswith(f".{fmt}") for f in chunks)
    saved = len(chunks)
    missing = 15 - sum(min(2, 15 - 2 * k) for k in saves)
    log = tmp_path / "calls"
    log.mkdir()

    def counted(alpha, x):  # runs on a worker from a pickled copy: it counts its calls in files
        (log / f"{alpha}_{x}_{len(os.listdir(log))}").touch()
        return ml_value(alpha, x)

    def calls():
        return len(os.listdir(log))

    res = run(counted, folder)
    assert (res.loaded, res.computed) == (saved, 8 - saved)
    assert calls() == missing
    pd.testing.assert_frame_equal(res.table, full)
    again = run(counted, folder)
    assert (again.loaded, again.computed) == (8, 0) and calls() == missing
    pd.testing.assert_frame_equal(again.table, full)
    with pytest.raises(ValueError, match="checkpoint"):
        sweep.map(ml_value, grid, client=client, chunk=3, progress=False, checkpoint=folder)


def test_a_csv_checkpoint_resumes_with_parquet_available(client, tmp_path, monkeypatch):
    grid = {"alpha": [0.5, 1.0], "x": [1.0, 2.0, 3.0]}
    full = sweep.map(ml_value, grid, client=client, chunk=2, progress=False).table
    folder = tmp_path / "mixed"
    with monkeypatch.context() as m:
        m.setattr(_map, "_pd", None)
        sweep.map(ml_value, grid, client=client, chunk=2, progress=False, checkpoint=folder)
    os.remove(folder / "chunk_000001.csv")
    res = sweep.map(ml_value, grid, client=client, chunk=2, progress=False, checkpoint=folder)
    assert (res.loaded, res.computed) == (2, 1)
    assert sorted(os.listdir(folder)) == ["chunk_000000.csv", "chunk_000001.parquet", "chunk_000002.csv",
                                          "manifest.json"]
    pd.testing.assert_frame_equal(res.table, full)


def test_seeds_do_not_depend_on_workers_or_chunks(client):
    cases = {"x": [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0]}
    root = 20261217
    ref = [x + np.random.default_rng(s).standard_normal(3)
           for x, s in zip(cases["x"], np.random.SeedSequence(root).spawn(7))]
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=":0") as one, distributed.Client(one) as c1:
        runs = [sweep.map(noisy, cases, client=c1, chunk=7, seed=root, progress=False)]
    runs += [sweep.map(noisy, cases, client=client, chunk=k, seed=root, progress=False) for k in (1, 3)]
    for res in runs:
        for got, want in zip(res.table["value"], ref):
            np.testing.assert_array_equal(got, want)
    other = sweep.map(noisy, cases, client=client, seed=root + 1, progress=False)
    assert not np.array_equal(other.table["value"].iloc[0], ref[0])


def test_address_runs_on_that_cluster(client):
    res = sweep.map(ml_value, {"alpha": [1.0], "x": [1.0, 2.0]}, address=client.scheduler.address,
                    progress=False)
    np.testing.assert_allclose(res.table["value"], np.exp([-1.0, -2.0]), rtol=1e-13)


def test_progress_false_prints_nothing_and_true_reports(client, capfd):
    sweep.map(ml_value, {"alpha": [1.0], "x": [1.0]}, client=client, progress=False)
    out, err = capfd.readouterr()
    assert out == "" and err == ""
    sweep.map(ml_value, {"alpha": [1.0], "x": [1.0]}, client=client, progress=True)
    out, err = capfd.readouterr()
    assert "1/1" in out + err and f"dashboard {client.dashboard_link}" in err


@pytest.mark.parametrize("kwargs, match", [
    ({"fn": 3, "cases": {"x": [1]}}, "fn"),
    ({"fn": ml_value, "cases": {}}, "cases"),
    ({"fn": ml_value, "cases": []}, "cases"),
    ({"fn": ml_value, "cases": {"x": []}}, "cases.*'x'"),
    ({"fn": ml_value, "cases": [1, 2]}, "cases"),
    ({"fn": ml_value, "cases": {"x": [1]}, "chunk": 0}, "chunk"),
    ({"fn": ml_value, "cases": {"x": [1]}, "seed": -1}, "seed"),
    ({"fn": ml_value, "cases": {"x": [1]}, "address": "tcp://127.0.0.1:1"}, "client or address"),
])
def test_bad_input_raises_value_error_naming_the_parameter(client, kwargs, match):
    if "address" in kwargs:
        kwargs = dict(kwargs, client=client)
    with pytest.raises(ValueError, match=match):
        sweep.map(**kwargs)


def test_import_fracpp_does_not_import_dask():
    code = ("import sys, fracpp; assert 'dask' not in sys.modules and 'distributed' not in sys.modules; "
            "fracpp.sweep; assert 'distributed' in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)
