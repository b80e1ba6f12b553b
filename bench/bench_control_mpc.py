"""Benchmark: the MPC's solve time per step against OSQP, do-mpc (CasADi/IPOPT) and SciPy SLSQP.

Run: ``.venv/bin/python bench/bench_control_mpc.py [--steps 120] [--budget 1e-3] [--dompc-steps 2]``
(a few minutes: do-mpc takes tens of seconds per step on the ~400-state kernel model).

The problem of the issue's "Performance" section: 2 x 2, ``Np = 40``, ``Nu = 10`` (20 decision
variables), input bounds ``[-255, 255]`` and rate bounds ``[-20, 20]`` counts per sample, on the
Peltier heating model (eq. 5.14) as a discrete linear prediction model at ``Ts = 0.2`` s (the
exact FO predictor of ``fracpp.control.mpc_model(..., method="kernel")``), ``W_y = diag(1, 0.5)``,
``W_du = 1e-3``.

1. Linear case, one closed-loop run: fracpp's ``Mpc`` (warm) controls the nominal model (reference steps ``[2, 5]`` then ``[1.5, 4]`` degC above rest); at
   every step the same problem (model state, disturbance estimate, previous input, reference) is
   posed to every solver, each warm-started from its own previous solution:
   - OSQP on the condensed QP (condensed in numpy, :class:`fracpp.lab.mpc_study.CondensedQp`),
     warm (``update`` + ``solve``) and cold (setup + solve, a new solver per step);
   - do-mpc on the same discrete linear model, moves blocked after ``Nu`` (IPOPT);
   - SciPy SLSQP on the condensed QP with its analytic gradient.
   Per solver: median, 95th percentile and worst solve time, and the cost relative to the best
   of all solvers at the same step (each plan evaluated by one numpy cost function).
   fracpp's ``Mpc`` warm (the loop's controller) and cold (reset to the step's state, no previous
   plan) with a time budget per step: median, worst and the budget-hit rate.
2. The switched (nonlinear) case, reported separately: fracpp's ``Mpc`` on the switched model of
   eqs. 5.13/5.14 (``switched_mpc_model``), against OSQP on the convex QP restricted to heating
   (``u <= 0``, the branch the references need), each plan evaluated by the switched cost.
"""
from __future__ import annotations

import argparse
import time
import warnings
from types import SimpleNamespace

import numpy as np
from scipy import sparse
from scipy.optimize import minimize

import fracpp.control as fc
from fracpp.lab import mpc_study as ms

NP, NU = 40, 10
WY = (1.0, 0.5)
WDU = 1e-3
U_MAX = 255.0
DU_MAX = 20.0
#: OSQP's absolute and relative tolerance.
EPS = 1e-7


def prediction_model():
    """The heating model (eq. 5.14) as the exact FO predictor, and how it was made."""
    _, heating = ms.peltier_models()
    return fc.mpc_model(heating, ms.TS, method="kernel"), "kernel (fracpp.control.mpc_model)"


class OsqpPeer:
    """OSQP on the condensed QP: ``warm`` keeps one solver (update + solve), else a new one;
    inputs in ``[u_min, u_max]``, moves within ``+-DU_MAX``."""

    def __init__(self, qp, warm=True, u_min=-U_MAX, u_max=U_MAX):
        import osqp

        self.osqp = osqp
        self.qp = qp
        self.warm = warm
        self.u_min, self.u_max = u_min, u_max
        m, Nu = qp.m, qp.Nu
        self.Acon = sparse.csc_matrix(np.vstack([np.eye(Nu * m), qp.S]))
        self.P = sparse.csc_matrix(np.triu(2 * qp.P))
        self.solver = None

    def _bounds(self, u_prev):
        qp = self.qp
        n = qp.Nu * qp.m
        lo = np.concatenate([np.full(n, self.u_min), np.full(n, -DU_MAX) + qp.E @ u_prev])
        hi = np.concatenate([np.full(n, self.u_max), np.full(n, DU_MAX) + qp.E @ u_prev])
        return lo, hi

    def solve(self, x, d, r, u_prev):
        q = 2 * self.qp.linear_term(x, d, r, u_prev)
        lo, hi = self._bounds(u_prev)
        t0 = time.perf_counter()
        if self.solver is None or not self.warm:
            self.solver = self.osqp.OSQP()
            self.solver.setup(P=self.P, q=q, A=self.Acon, l=lo, u=hi, eps_abs=EPS, eps_rel=EPS,
                              polishing=False, verbose=False, warm_starting=self.warm)
        else:
            self.solver.update(q=q, l=lo, u=hi)
        res = self.solver.solve(raise_error=False)
        elapsed = time.perf_counter() - t0
        if res.info.status_val not in (1, 2):   # solved, solved inaccurate
            return np.full(q.size, np.nan), elapsed
        return res.x, elapsed


class SlsqpPeer:
    """SciPy SLSQP on the condensed QP (analytic gradient), warm-started from the shifted plan."""

    def __init__(self, qp):
        self.qp = qp
        self.plan = np.zeros(qp.Nu * qp.m)

    def solve(self, x, d, r, u_prev):
        qp = self.qp
        P2 = 2 * qp.P
        q2 = 2 * qp.linear_term(x, d, r, u_prev)
        off = qp.E @ u_prev
        x0 = np.concatenate([self.plan[qp.m:], self.plan[-qp.m:]])
        x0 = np.clip(x0, u_prev[np.arange(x0.size) % qp.m] - DU_MAX * (1 + np.arange(x0.size) // qp.m),
                     u_prev[np.arange(x0.size) % qp.m] + DU_MAX * (1 + np.arange(x0.size) // qp.m))
        # in units of the input limit, the cost relative to its value at the start: the same
        # problem, conditioned for SLSQP's absolute tolerances
        sc = U_MAX
        P2s, q2s = P2 * sc * sc, q2 * sc
        z0 = x0 / sc
        fs = max(1.0, abs(0.5 * z0 @ P2s @ z0 + q2s @ z0))
        Ss, offs, dus = qp.S * sc, off, DU_MAX
        cons = [{"type": "ineq", "fun": lambda z: dus - (Ss @ z - offs), "jac": lambda z: -Ss},
                {"type": "ineq", "fun": lambda z: (Ss @ z - offs) + dus, "jac": lambda z: Ss}]
        t0 = time.perf_counter()
        res = minimize(lambda z: (0.5 * z @ P2s @ z + q2s @ z) / fs, z0, jac=lambda z: (P2s @ z + q2s) / fs,
                       method="SLSQP", bounds=[(-1.0, 1.0)] * z0.size, constraints=cons,
                       options={"ftol": 1e-12, "maxiter": 500})
        res.x = res.x * sc
        elapsed = time.perf_counter() - t0
        self.plan = res.x
        return res.x, elapsed


class DoMpcPeer:
    """do-mpc on the same discrete model: state ``[x; u_prev; c; k]`` with ``c = d - r`` held and
    ``k`` the step counter; the input applied is do-mpc's input for ``k < Nu`` and the held one
    after (move blocking), rate bounds as constraints on the applied move; IPOPT (do-mpc's
    default), warm-started from its previous solution."""

    def __init__(self, model, Np=NP, Nu=NU):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import casadi
            import do_mpc
        A, B, C = (np.asarray(getattr(model, k), dtype=float) for k in ("A", "B", "C"))
        n, m, p = A.shape[0], B.shape[1], C.shape[0]
        self.n, self.m, self.p, self.Nu = n, m, p, Nu
        mdl = do_mpc.model.Model("discrete")
        x = mdl.set_variable("_x", "x", shape=(n, 1))
        up = mdl.set_variable("_x", "up", shape=(m, 1))
        c = mdl.set_variable("_x", "c", shape=(p, 1))
        k = mdl.set_variable("_x", "k", shape=(1, 1))
        u = mdl.set_variable("_u", "u", shape=(m, 1))
        free = casadi.if_else(k < Nu, 1.0, 0.0)
        v = free * u + (1 - free) * up          # the move applied: held after Nu
        mdl.set_rhs("x", casadi.DM(A) @ x + casadi.DM(B) @ v)
        mdl.set_rhs("up", v)
        mdl.set_rhs("c", c)
        mdl.set_rhs("k", k + 1)
        mdl.setup()
        mpc = do_mpc.controller.MPC(mdl)
        mpc.settings.n_horizon = Np
        mpc.settings.t_step = float(getattr(model, "Ts", ms.TS))
        mpc.settings.store_full_solution = False
        mpc.settings.nlpsol_opts = {"ipopt.print_level": 0, "print_time": 0, "ipopt.sb": "yes",
                                    "ipopt.tol": 1e-9}
        Wy = casadi.DM(np.diag(WY))
        x, up, c, k, u = mdl.x["x"], mdl.x["up"], mdl.x["c"], mdl.x["k"], mdl.u["u"]
        free = casadi.if_else(k < Nu, 1.0, 0.0)
        e = casadi.DM(C) @ x + c
        du = u - up
        # after Nu the free input does not act: its move is penalised only to make it unique
        mpc.set_objective(lterm=e.T @ Wy @ e + WDU * (du.T @ du), mterm=e.T @ Wy @ e)
        mpc.set_rterm(u=0.0)
        mpc.scaling["_u", "u"] = U_MAX
        mpc.bounds["lower", "_u", "u"] = -U_MAX
        mpc.bounds["upper", "_u", "u"] = U_MAX
        mpc.set_nl_cons("rate_hi", free * du, ub=DU_MAX)
        mpc.set_nl_cons("rate_lo", -free * du, ub=DU_MAX)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            mpc.setup()
        self.mpc = mpc
        self.started = False

    def solve(self, x, d, r, u_prev):
        x0 = np.concatenate([x, u_prev, d - np.asarray(r, dtype=float), [0.0]]).reshape(-1, 1)
        mpc = self.mpc
        if not self.started:
            mpc.x0 = x0
            mpc.set_initial_guess()
            self.started = True
        t0 = time.perf_counter()
        mpc.make_step(x0)
        elapsed = time.perf_counter() - t0
        U = np.concatenate([np.asarray(mpc.opt_x_num_unscaled["_u", j, 0]).ravel() for j in range(self.Nu)])
        return U, elapsed


class FracppPeer:
    """``fracpp.control.Mpc`` posed the same problem: the measurement handed to ``step`` is
    ``C x + D u_prev + d``, so that its disturbance estimate is ``d`` when its model state is
    ``x``. ``warm``: one controller driving the loop (its state is the loop's); cold: a
    controller reset to ``(x, u_prev)`` before each step (no previous plan)."""

    def __init__(self, model, warm=True, Np=NP, Nu=NU, **options):
        self.model = model
        self.warm = warm
        self.Nu = Nu
        self.mpc = fc.Mpc(model, Np, Nu, wy=WY, wdu=WDU, u_min=-U_MAX, u_max=U_MAX, du_min=-DU_MAX,
                          du_max=DU_MAX, **options)
        self.C, self.D = np.asarray(model.C), np.asarray(model.D)
        self.statuses = {}

    def _v(self, u):
        if self.model.input_map == "split_sign":
            return np.concatenate([np.maximum(u, 0), np.minimum(u, 0)])
        return u

    def solve(self, x, d, r, u_prev):
        if not self.warm:
            self.mpc.reset(x, u_prev)
        y = self.C @ x + self.D @ self._v(u_prev) + d
        t0 = time.perf_counter()
        self.mpc.step(y, r)
        wall = time.perf_counter() - t0
        st = self.mpc.status
        key = getattr(st.status, "name", str(st.status))
        self.statuses[key] = self.statuses.get(key, 0) + 1
        U = np.asarray(self.mpc.planned_inputs())[:, :self.Nu].T.reshape(-1)
        self.wall = wall
        return U, float(st.solve_time)


def _stats(times):
    t = np.asarray(times) * 1e3
    return np.median(t), np.percentile(t, 95), np.max(t)


def _table(peers, times, costs, ref_name):
    print(f"   {'solver':<30}{'median ms':>11}{'p95 ms':>11}{'worst ms':>11}"
          f"{'cost rel. best: median':>24}{'max':>10}")
    for name in peers:
        med, p95, mx = _stats(times[name])
        c = np.asarray(costs[name])
        failed = int(np.count_nonzero(~np.isfinite(c)))
        print(f"   {name:<30}{med:>11.3f}{p95:>11.3f}{mx:>11.3f}{np.nanmedian(c):>24.1e}{np.nanmax(c):>10.1e}"
              + (f"  ({failed} steps without a solution)" if failed else ""))
    ref = np.median(np.asarray(times[ref_name]))
    print(f"   ratios of median solve time to {ref_name}: "
          + ", ".join(f"{n} {np.median(times[n]) / ref:.3g}" for n in peers if n != ref_name))


def linear_case(steps, budget, dompc_steps):
    model, how = prediction_model()
    qp = ms.CondensedQp(model, NP, NU, WY, 0.0, WDU)
    print(f"1. linear case: 2 x 2, Np {NP}, Nu {NU} ({NU * 2} decision variables), |u| <= {U_MAX:g}, "
          f"|du| <= {DU_MAX:g}; model: {how}, {qp.n} states, Ts {ms.TS} s; {steps} closed-loop steps")
    peers = {"fracpp Mpc warm": FracppPeer(model, warm=True, time_budget=budget),
             "fracpp Mpc cold": FracppPeer(model, warm=False, time_budget=budget)}
    peers.update({"OSQP warm": OsqpPeer(qp, warm=True), "OSQP cold (setup+solve)": OsqpPeer(qp, warm=False),
                  "SciPy SLSQP": SlsqpPeer(qp)})
    if dompc_steps > 0:
        t0 = time.perf_counter()
        peers["do-mpc (IPOPT)"] = DoMpcPeer(model)
        print(f"   do-mpc setup {time.perf_counter() - t0:.2f} s")
    driver = "fracpp Mpc warm"
    times = {k: [] for k in peers}
    costs = {k: [] for k in peers}
    x = np.zeros(qp.n)
    u_prev = np.zeros(2)
    d = np.zeros(2)
    for k in range(steps):
        r = np.array([2.0, 5.0]) if k < steps // 2 else np.array([1.5, 4.0])
        step_costs, plans = {}, {}
        for name, peer in peers.items():
            if name == "do-mpc (IPOPT)" and k >= dompc_steps:
                continue
            U, dt = peer.solve(x, d, r, u_prev)
            times[name].append(dt)
            plans[name] = U
            step_costs[name] = qp.cost(U, x, d, r, u_prev)
        best = np.nanmin(list(step_costs.values()))
        scale = max(abs(best), 1e-12)
        for name in step_costs:
            costs[name].append((step_costs[name] - best) / scale)
        u = np.clip(plans[driver][:2], -U_MAX, U_MAX)
        x = qp.A @ x + qp.B @ u
        u_prev = u
    print(f"   the loop is driven by {driver}; fracpp's times are its status.solve_time (C++), the "
          f"others' wall time around the solve call; do-mpc on the first {min(dompc_steps, steps)} steps")
    _table(peers, times, costs, "OSQP warm")
    for name in ("fracpp Mpc warm", "fracpp Mpc cold"):
        n_budget = peers[name].statuses.get("time_budget", 0)
        print(f"   {name}: budget {budget * 1e3:g} ms hit in {n_budget} of {steps} steps "
              f"({100.0 * n_budget / steps:.1f} %); statuses {peers[name].statuses}")
    print()


def switched_case(steps, budget):
    print("2. switched case (split_sign, eqs. 5.13/5.14 by sign of each input): same horizons and bounds")
    cooling, heating = ms.peltier_models()
    model = fc.switched_mpc_model(cooling, heating, ms.TS, method="kernel")
    A, B, C, D = (np.asarray(getattr(model, k)) for k in "ABCD")
    m = 2
    lin = ms.CondensedQp(SimpleNamespace(A=A, B=B, C=C, D=D, input_map="linear"), NP, NU, WY, 0.0, WDU)

    def split(U):
        Um = U.reshape(NU, m)
        return np.hstack([np.maximum(Um, 0), np.minimum(Um, 0)]).reshape(-1)

    def cost(U, x, d, r, u_prev):
        """J of the switched model: outputs of the split inputs, move weights on u."""
        e = lin.offset(x, d, r) + lin.Gamma @ split(U)
        du = U.reshape(NU, m) - np.vstack([u_prev, U.reshape(NU, m)[:-1]])
        return float(e @ lin.Wy_all @ e + WDU * np.sum(du**2))

    heat = SimpleNamespace(A=A, B=B[:, m:], C=C, D=D[:, m:], input_map="linear")
    hqp = ms.CondensedQp(heat, NP, NU, WY, 0.0, WDU)
    osqp_heat = OsqpPeer(hqp, warm=True, u_max=0.0)
    peers = {"fracpp Mpc warm": FracppPeer(model, warm=True, time_budget=budget),
             "fracpp Mpc cold": FracppPeer(model, warm=False, time_budget=budget),
             "OSQP, heating orthant (u <= 0)": osqp_heat}
    times = {k: [] for k in peers}
    costs = {k: [] for k in peers}
    x = np.zeros(A.shape[0])
    u_prev = np.zeros(m)
    d = np.zeros(2)
    for k in range(steps):
        r = np.array([2.0, 5.0]) if k < steps // 2 else np.array([1.5, 4.0])
        vals, plans = {}, {}
        for name, peer in peers.items():
            U, dt = peer.solve(x, d, r, u_prev)
            times[name].append(dt)
            plans[name] = U
            vals[name] = cost(U, x, d, r, u_prev)
        best = np.nanmin(list(vals.values()))
        for name in peers:
            costs[name].append((vals[name] - best) / max(abs(best), 1e-12))
        u = np.clip(plans["fracpp Mpc warm"][:m], -U_MAX, U_MAX)
        x = A @ x + B @ np.concatenate([np.maximum(u, 0), np.minimum(u, 0)])
        u_prev = u
    print(f"   model: {model.description}, {A.shape[0]} states; OSQP solves the convex QP restricted to "
          "u <= 0 (heating only): an upper bound of the optimum, reached when no input should cool")
    _table(peers, times, costs, "OSQP, heating orthant (u <= 0)")
    for name in ("fracpp Mpc warm", "fracpp Mpc cold"):
        print(f"   {name}: statuses {peers[name].statuses}")
    print()


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=120, help="closed-loop steps")
    p.add_argument("--budget", type=float, default=1e-3, help="fracpp Mpc's time budget per step (s)")
    p.add_argument("--dompc-steps", type=int, default=2,
                   help="closed-loop steps do-mpc solves (the first ones: tens of seconds each on the "
                        "kernel model's ~400 states)")
    args = p.parse_args(argv)
    linear_case(args.steps, args.budget, args.dompc_steps)
    switched_case(args.steps, args.budget)


if __name__ == "__main__":
    main()
