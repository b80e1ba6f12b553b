"""Parameter sweeps and Monte Carlo studies on Dask (``dask.distributed``).

:func:`map` evaluates a function over a grid of parameters or a list of cases on a Dask cluster
(a local one it starts itself, an existing :class:`distributed.Client`, or a scheduler address)
and returns a tidy table with one row per case, failed cases included. Seeds are spawned per
case from one root seed (numpy ``SeedSequence``), so a result does not depend on the number of
workers, the chunking or the order in which the chunks finish; finished chunks can be written to
a checkpoint folder so that an interrupted study resumes where it stopped.

``import fracpp`` does not import this module nor Dask: ``import fracpp.sweep`` does (Dask is the
optional extra ``fracpp[distributed]``).

The ready studies of :mod:`fracpp.sweep.studies` (:func:`inverse_response_map`,
:func:`identification_monte_carlo`, :func:`robustness`, :func:`tuning_grid` and their result
classes) are exported here too.

Examples
--------
>>> import fracpp, fracpp.sweep
>>> res = fracpp.sweep.map(lambda alpha, t: float(fracpp.mittag_leffler(-t ** alpha, alpha)),
...                        {"alpha": [0.5, 0.9], "t": [1.0, 2.0]}, progress=False)
>>> res.table.columns.tolist()
['alpha', 't', 'value', 'ok', 'error']
"""
from . import studies
from ._map import SweepResult, case_rng, cases_of, local_cluster, map
from .studies import *  # noqa: F401,F403

__all__ = ["map", "cases_of", "case_rng", "local_cluster", "SweepResult", *studies.__all__]
