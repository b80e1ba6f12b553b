"""fracpp.control.Mpc against independent references: OSQP on a QP condensed here in numpy (lifted
prediction and a blocking matrix, not the C++ cumulative-sum condensing), numpy lstsq for the
unconstrained case, closed loops simulated here, and the orthant enumeration of the switched case.
"""
import itertools
import time
from types import SimpleNamespace

import numpy as np
import osqp
import pytest
from scipy import sparse

import fracpp
from fracpp.control import Mpc, MpcSolveStatus


def random_model(rng, n, m, ny, rho=0.9, split=False):
    A = rng.standard_normal((n, n))
    A *= rho / np.max(np.abs(np.linalg.eigvals(A)))
    nb = 2 * m if split else m
    return SimpleNamespace(A=A, B=rng.standard_normal((n, nb)), C=rng.standard_normal((ny, n)),
                           D=np.zeros((ny, nb)), Ts=0.1, input_map="split_sign" if split else "linear")


def lifted(model, Np, Nu, cols):
    """Y = Ox x0 + Gam E z: full lifted prediction y(k+1..k+Np) from u(k..k+Np-1) (model columns
    ``cols`` of B), and E the blocking matrix (u(k+j) = z_min(j, Nu-1))."""
    A, B, C = model.A, model.B[:, cols], model.C
    n, m, ny = A.shape[0], B.shape[1], C.shape[0]
    Ox = np.vstack([C @ np.linalg.matrix_power(A, j) for j in range(1, Np + 1)])
    Gam = np.zeros((ny * Np, m * Np))
    for j in range(1, Np + 1):
        for i in range(j):
            Gam[(j - 1) * ny:j * ny, i * m:(i + 1) * m] = C @ np.linalg.matrix_power(A, j - 1 - i) @ B
    E = np.zeros((m * Np, m * Nu))
    for j in range(Np):
        l = min(j, Nu - 1)
        E[j * m:(j + 1) * m, l * m:(l + 1) * m] = np.eye(m)
    return Ox, Gam @ E, E


def diff_matrix(m, Nu):
    return np.eye(m * Nu) - np.eye(m * Nu, k=-m)


class Instance:
    """The condensed problem of one step, built in numpy."""

    def __init__(self, model, Np, Nu, wy, wu, wdu, x0, u0, r, bounds):
        self.m = model.B.shape[1]
        self.ny = model.C.shape[0]
        self.Np, self.Nu = Np, Nu
        Ox, self.G, self.E = lifted(model, Np, Nu, slice(None))
        self.free = Ox @ x0
        self.R = np.tile(r, Np)
        self.Wy = np.tile(wy, Np)
        self.Wu = np.tile(wu, Np)
        self.Wdu = np.tile(wdu, Nu)
        self.S = diff_matrix(self.m, Nu)
        self.s0 = np.concatenate([u0, np.zeros(self.m * (Nu - 1))])
        self.u0 = u0
        self.b = bounds

    def eps(self, z):
        """Per-sample slacks of the soft output bounds, (Np, ny)."""
        y = (self.free + self.G @ z).reshape(self.Np, self.ny)
        return np.maximum(0.0, np.maximum(y - self.b["y_max"], self.b["y_min"] - y))

    def cost(self, z, rho, lin=0.0):
        e = self.free + self.G @ z - self.R
        u = self.E @ z
        du = self.S @ z - self.s0
        eps = self.eps(z)
        return e @ (self.Wy * e) + u @ (self.Wu * u) + du @ (self.Wdu * du) + rho * np.sum(eps ** 2) + lin * np.sum(eps)

    def violation(self, z):
        b = self.b
        U = z.reshape(self.Nu, self.m)
        dU = np.diff(np.vstack([self.u0, U]), axis=0)
        return max(np.max(b["u_min"] - U), np.max(U - b["u_max"]), np.max(b["du_min"] - dU),
                   np.max(dU - b["du_max"]), 0.0)

    def osqp(self, rho, lin=0.0):
        """OSQP on the QP with explicit slacks: one per bounded output and sample, eps >= 0,
        y - eps <= y_max, y + eps >= y_min, penalty rho eps^2 + lin eps."""
        nz, Nu, Np, ny = self.m * self.Nu, self.Nu, self.Np, self.ny
        soft = np.flatnonzero(np.isfinite(self.b["y_max"]) | np.isfinite(self.b["y_min"]))
        ns = soft.size * Np
        H = self.G.T @ (self.Wy[:, None] * self.G) + self.E.T @ (self.Wu[:, None] * self.E) \
            + self.S.T @ (self.Wdu[:, None] * self.S)
        q = 2 * (self.G.T @ (self.Wy * (self.free - self.R)) - self.S.T @ (self.Wdu * self.s0))
        P = np.zeros((nz + ns, nz + ns))
        P[:nz, :nz] = 2 * H
        P[nz:, nz:] = 2 * rho * np.eye(ns)
        q = np.concatenate([q, np.full(ns, lin)])
        I = np.eye(nz + ns)
        rows = [I[:nz], np.hstack([self.S, np.zeros((nz, ns))])]
        lo = [np.tile(self.b["u_min"], Nu), np.tile(self.b["du_min"], Nu) + self.s0]
        hi = [np.tile(self.b["u_max"], Nu), np.tile(self.b["du_max"], Nu) + self.s0]
        if ns:
            rows.append(I[nz:])
            lo.append(np.zeros(ns))
            hi.append(np.full(ns, np.inf))
            for q_i, i in enumerate(soft):
                sel = np.arange(Np) * ny + i
                Gi = np.hstack([self.G[sel], np.zeros((Np, ns))])
                cols = nz + q_i * Np + np.arange(Np)
                up, dn = Gi.copy(), Gi.copy()
                up[np.arange(Np), cols] = -1.0
                dn[np.arange(Np), cols] = 1.0
                rows += [up, dn]
                lo += [np.full(Np, -np.inf), self.b["y_min"][i] - self.free[sel]]
                hi += [self.b["y_max"][i] - self.free[sel], np.full(Np, np.inf)]
        prob = osqp.OSQP()
        prob.setup(sparse.csc_matrix(np.triu(P)), q, sparse.csc_matrix(np.vstack(rows)), np.concatenate(lo),
                   np.concatenate(hi), eps_abs=1e-10, eps_rel=1e-10, polishing=True, verbose=False,
                   max_iter=200000)
        return prob.solve(raise_error=True).x[:nz]


def random_instance(rng, soft=False):
    n, m, ny = rng.integers(2, 7), rng.integers(1, 3), rng.integers(1, 3)
    Np = int(rng.integers(5, 16))
    Nu = int(rng.integers(1, min(4, Np) + 1))
    model = random_model(rng, n, m, ny)
    wy, wu, wdu = rng.uniform(0.5, 2, ny), rng.uniform(0, 0.1, m), rng.uniform(0.01, 0.5, m)
    umax = rng.uniform(0.2, 1.0, m)
    b = dict(u_min=-rng.uniform(0.2, 1.0, m), u_max=umax, du_min=np.full(m, -np.inf), du_max=np.full(m, np.inf),
             y_min=np.full(ny, -np.inf), y_max=np.full(ny, np.inf))
    if rng.random() < 0.7:
        b["du_min"], b["du_max"] = -rng.uniform(0.05, 0.5, m), rng.uniform(0.05, 0.5, m)
    if soft:  # soft output bounds, often violated by the unconstrained optimum
        b["y_max"] = rng.uniform(-0.5, 2.0, ny)
        b["y_min"] = b["y_max"] - rng.uniform(0.5, 3.0, ny)
    x0, r = rng.standard_normal(n), 3 * rng.standard_normal(ny)
    u0 = rng.uniform(b["u_min"], b["u_max"])
    return model, Np, Nu, wy, wu, wdu, x0, u0, r, b


def mpc_for(model, Np, Nu, wy, wu, wdu, b, **kw):
    kw.setdefault("disturbance", "none")
    return Mpc(model, Np, Nu, wy=wy, wu=wu, wdu=wdu, u_min=b["u_min"], u_max=b["u_max"], du_min=b["du_min"],
               du_max=b["du_max"], y_min=b["y_min"], y_max=b["y_max"], **kw)


def test_random_instances_match_osqp_optimum():
    """1000 seeded instances with active input bounds and (70 %) rate bounds, each solved by both
    solvers (the active-set QP and NLopt) against one OSQP reference."""
    rng = np.random.default_rng(2026)
    rho = 1e4
    solvers = ("active_set", "nlopt")
    worst_rel, worst_viol, t_mpc = dict.fromkeys(solvers, 0.0), dict.fromkeys(solvers, 0.0), dict.fromkeys(solvers, 0.0)
    for trial in range(1000):
        model, Np, Nu, wy, wu, wdu, x0, u0, r, b = random_instance(rng)
        inst = Instance(model, Np, Nu, wy, wu, wdu, x0, u0, r, b)
        J_ref = inst.cost(inst.osqp(rho), rho)
        for solver in solvers:
            mpc = mpc_for(model, Np, Nu, wy, wu, wdu, b, slack_weight=rho, solver=solver)
            mpc.reset(x0, u0)
            t0 = time.perf_counter()
            mpc.step(model.C @ x0, r)
            t_mpc[solver] += time.perf_counter() - t0
            z = mpc.planned_inputs()[:, :Nu].T.ravel()
            J = inst.cost(z, rho)
            worst_rel[solver] = max(worst_rel[solver], abs(J - J_ref) / abs(J_ref))
            worst_viol[solver] = max(worst_viol[solver], inst.violation(z))
            assert abs(J - J_ref) <= 1e-6 * abs(J_ref) + 1e-12, (solver, trial, J, J_ref, mpc.status)
            assert inst.violation(z) <= 1e-9, (solver, trial, inst.violation(z))
            assert abs(mpc.status.cost - J) <= 1e-9 * abs(J) + 1e-12, (solver, trial, mpc.status.cost, J)
    for solver in solvers:
        print(f"{solver}: worst relative cost gap {worst_rel[solver]:.2e}, worst violation "
              f"{worst_viol[solver]:.2e}, mean MPC step {1e3 * t_mpc[solver] / 1000:.3f} ms")


@pytest.mark.parametrize("solver, rho, lin", [("active_set", 100.0, 0.0), ("active_set", 1e3, 0.0),
                                              ("active_set", 10.0, 30.0), ("nlopt", 100.0, 0.0)])
def test_soft_output_bounds_against_osqp(solver, rho, lin):
    """Soft output bounds (squared per-sample slacks) on 150 seeded instances: the hard
    constraints always hold and the plan is never better than OSQP's optimum (a check of both
    sides); the exact active-set QP (slack variables) reaches the optimum to 1e-6 on every
    instance, NLopt in at least 95 % of them at rho = 100 (measured: its quasi-Newton methods miss
    it on about 1 %, see the closing note)."""
    rng = np.random.default_rng(77)
    reached, total = 0, 0
    for trial in range(150):
        model, Np, Nu, wy, wu, wdu, x0, u0, r, b = random_instance(rng, soft=True)
        inst = Instance(model, Np, Nu, wy, wu, wdu, x0, u0, r, b)
        mpc = mpc_for(model, Np, Nu, wy, wu, wdu, b, slack_weight=rho, solver=solver, slack_linear_weight=lin)
        mpc.reset(x0, u0)
        mpc.step(model.C @ x0, r)
        z = mpc.planned_inputs()[:, :Nu].T.ravel()
        J, J_ref = inst.cost(z, rho, lin), inst.cost(inst.osqp(rho, lin), rho, lin)
        assert mpc.status.cost == pytest.approx(J, rel=1e-9, abs=1e-12), trial
        assert inst.violation(z) <= 1e-9, trial
        assert J >= J_ref - 1e-7 * abs(J_ref), (trial, J, J_ref)
        assert mpc.status.output_violation == pytest.approx(inst.eps(z).max(), rel=1e-9, abs=1e-12)
        total += 1
        reached += J <= J_ref + 1e-6 * abs(J_ref)
    print(f"soft output bounds ({solver}, rho {rho:g}, linear {lin:g}): optimum reached in {reached}/{total}")
    assert reached >= (total if solver == "active_set" else 0.95 * total)


def _osqp_solve(H, f, A, b, lb, ub):
    """OSQP on min 1/2 x'Hx + f'x, A x <= b, lb <= x <= ub (tight tolerances, polished)."""
    n = H.shape[0]
    M = np.vstack([A, np.eye(n)])
    prob = osqp.OSQP()
    prob.setup(sparse.csc_matrix(np.triu(H)), f, sparse.csc_matrix(M), np.concatenate([np.full(len(b), -np.inf), lb]),
               np.concatenate([b, ub]), eps_abs=1e-11, eps_rel=1e-11, eps_prim_inf=1e-9, polishing=True,
               verbose=False, max_iter=400000)
    return prob.solve(raise_error=False)


def test_dense_qp_matches_osqp_on_random_and_degenerate_qps():
    """fracpp._core.dense_qp_solve (Goldfarb-Idnani) against OSQP: random strictly convex QPs with
    rows through one point and dependent rows (degenerate), bounds; the optimal objective to 1e-7
    and the KKT residuals of the returned multipliers to 1e-9."""
    rng = np.random.default_rng(13)
    for trial in range(200):
        n, m = int(rng.integers(2, 15)), int(rng.integers(0, 30))
        M = rng.standard_normal((n, n))
        H = M @ M.T + 0.1 * np.eye(n)
        f = 10 * rng.standard_normal(n)
        x0 = rng.standard_normal(n)
        A = rng.standard_normal((m, n))
        if trial % 2 and m >= 4:  # dependent rows, all through x0
            A[1] = A[0]
            A[3] = A[0] + 2 * A[2]
        b = A @ x0 + np.where(rng.random(m) < 0.5, 0.0, rng.random(m))
        lb = np.where(rng.random(n) < 0.3, x0 - rng.random(n), -np.inf)
        ub = np.where(rng.random(n) < 0.3, x0 + rng.random(n) * (trial % 2), np.inf)
        r = fracpp._core.dense_qp_solve(H, f, A.reshape(m, n), b, lb, ub)
        ref = _osqp_solve(H, f, A, b, lb, ub)
        assert r.success, (trial, r.message)
        assert ref.info.status == "solved", trial
        J_ref = 0.5 * ref.x @ H @ ref.x + f @ ref.x
        assert r.objective == pytest.approx(J_ref, rel=1e-7, abs=1e-9), trial
        x, y, zb = r.x, r.multipliers, r.bound_multipliers
        scale = 1 + np.abs(H).max() * (1 + np.abs(x).max()) + np.abs(f).max()
        assert np.max(np.abs(H @ x + f + A.T @ y + zb)) <= 1e-9 * scale
        assert np.all(A @ x <= b + 1e-9 * (1 + np.abs(b))) and np.all(y >= 0)
        assert np.all(x >= lb - 1e-9) and np.all(x <= ub + 1e-9)


def test_dense_qp_reports_infeasible_constraints():
    """Contradictory rows (a'x <= -1, -a'x <= -1): status infeasible, as OSQP's certificate says."""
    rng = np.random.default_rng(4)
    for _ in range(20):
        n = int(rng.integers(2, 8))
        a = rng.standard_normal(n)
        A = np.vstack([a, -a, rng.standard_normal((3, n))])
        b = np.concatenate([[-1.0, -1.0], rng.random(3)])
        H = np.eye(n)
        f = rng.standard_normal(n)
        r = fracpp._core.dense_qp_solve(H, f, A, b, np.array([]), np.array([]))
        ref = _osqp_solve(H, f, A, b, np.full(n, -np.inf), np.full(n, np.inf))
        assert ref.info.status == "primal infeasible"
        assert not r.success and r.status == fracpp._core.DenseQpStatus.infeasible


def test_unconstrained_control_is_the_least_squares_solution():
    rng = np.random.default_rng(5)
    for _ in range(20):
        n, m, ny = rng.integers(2, 8), rng.integers(1, 3), rng.integers(1, 3)
        Np, Nu = int(rng.integers(4, 20)), 0
        Nu = int(rng.integers(1, Np + 1))
        model = random_model(rng, n, m, ny)
        wy, wu, wdu = rng.uniform(0.5, 2, ny), rng.uniform(0, 0.1, m), rng.uniform(0.01, 0.5, m)
        x0, u0, r = rng.standard_normal(n), rng.standard_normal(m), rng.standard_normal(ny)
        inf = np.full(m, np.inf)
        b = dict(u_min=-inf, u_max=inf, du_min=-inf, du_max=inf, y_min=np.full(ny, -np.inf), y_max=np.full(ny, np.inf))
        inst = Instance(model, Np, Nu, wy, wu, wdu, x0, u0, r, b)
        # min |sqrt(Wy)(free + G z - R)|^2 + |sqrt(Wu) E z|^2 + |sqrt(Wdu)(S z - s0)|^2
        M = np.vstack([np.sqrt(inst.Wy)[:, None] * inst.G, np.sqrt(inst.Wu)[:, None] * inst.E,
                       np.sqrt(inst.Wdu)[:, None] * inst.S])
        rhs = np.concatenate([np.sqrt(inst.Wy) * (inst.R - inst.free), np.zeros(m * Np), np.sqrt(inst.Wdu) * inst.s0])
        z = np.linalg.lstsq(M, rhs, rcond=None)[0]
        mpc = Mpc(model, Np, Nu, wy=wy, wu=wu, wdu=wdu, disturbance="none")
        mpc.reset(x0, u0)
        u = mpc.step(model.C @ x0, r)
        np.testing.assert_allclose(u, z[:m], rtol=1e-8, atol=1e-10)
        np.testing.assert_allclose(mpc.planned_inputs()[:, :Nu].T.ravel(), z, rtol=1e-8, atol=1e-10)
        assert mpc.status.status == MpcSolveStatus.converged


def closed_loop(mpc, plant, r, steps, dist):
    x = np.zeros(plant.A.shape[0])
    for _ in range(steps):
        y = plant.C @ x + dist
        u = mpc.step(y, r)
        x = plant.A @ x + plant.B @ u
    return plant.C @ x + dist


@pytest.mark.parametrize("case", ["disturbance", "gain", "other_plant"])
def test_offset_free_tracking(case):
    rng = np.random.default_rng(17)
    model = random_model(rng, 5, 2, 2, rho=0.85)
    plant = SimpleNamespace(**vars(model))
    dist = np.zeros(2)
    if case == "disturbance":
        dist = np.array([0.8, -1.1])
    elif case == "gain":
        plant.B = model.B * np.array([1.3, 0.8])
    else:
        plant.A = model.A * 0.9 + 0.02 * rng.standard_normal((5, 5))
        plant.B = model.B + 0.1 * rng.standard_normal((5, 2))
    r = np.array([1.0, -0.5])
    # Bounds that bind in the transient (NLopt path), not at the steady state.
    mpc = Mpc(model, 20, 4, wdu=0.5, u_min=-20, u_max=20, du_min=-1.0, du_max=1.0)
    y_end = closed_loop(mpc, plant, r, 500, dist)
    np.testing.assert_allclose(y_end, r, atol=1e-7)
    # Without the disturbance estimate the same loop keeps an offset (the test can fail).
    mpc_none = Mpc(model, 20, 4, wdu=0.5, u_min=-20, u_max=20, du_min=-1.0, du_max=1.0, disturbance="none")
    assert np.max(np.abs(closed_loop(mpc_none, plant, r, 500, dist) - r)) > 1e-3


def orthant_optimum(model, Np, Nu, wy, wdu, x0, u0, r, umax, rate):
    """Global optimum of the switched problem: the least cost over the sign orthants, each a convex
    QP (OSQP) with the sign as a bound and the model columns of that sign."""
    m = model.B.shape[1] // 2
    ny = model.C.shape[0]
    Ox, Gp, E = lifted(model, Np, Nu, slice(0, m))
    _, Gm, _ = lifted(model, Np, Nu, slice(m, 2 * m))
    free, R = Ox @ x0, np.tile(r, Np)
    Wy, Wdu = np.tile(wy, Np), np.tile(wdu, Nu)
    S = diff_matrix(m, Nu)
    s0 = np.concatenate([u0, np.zeros(m * (Nu - 1))])

    def cost(z):
        e = free + Gp @ np.maximum(z, 0) + Gm @ np.minimum(z, 0) - R
        du = S @ z - s0
        return e @ (Wy * e) + du @ (Wdu * du)

    best = (np.inf, None)
    for signs in itertools.product([1.0, -1.0], repeat=m * Nu):
        sg = np.array(signs)
        G = np.where(sg > 0, Gp, Gm)
        H = G.T @ (Wy[:, None] * G) + S.T @ (Wdu[:, None] * S)
        q = 2 * (G.T @ (Wy * (free - R)) - S.T @ (Wdu * s0))
        lo = np.where(sg > 0, 0.0, -umax)
        hi = np.where(sg > 0, umax, 0.0)
        Acon = np.eye(m * Nu)
        if rate:
            Acon = np.vstack([Acon, S])
            lo = np.concatenate([lo, rate["du_min"] + s0])
            hi = np.concatenate([hi, rate["du_max"] + s0])
        prob = osqp.OSQP()
        prob.setup(sparse.csc_matrix(np.triu(2 * H)), q, sparse.csc_matrix(Acon), lo, hi,
                   eps_abs=1e-10, eps_rel=1e-10, polishing=True, verbose=False, max_iter=200000)
        res = prob.solve(raise_error=False)
        if res.info.status_val not in (1, 2):  # an orthant the rate bounds make infeasible
            assert "infeasible" in res.info.status, res.info.status
            continue
        z = res.x
        if cost(z) < best[0]:
            best = (cost(z), z)
    return best, cost


def test_switched_model_reaches_the_orthant_enumeration_optimum():
    """Closed loops on split_sign models: at every step the plan is compared with the global
    optimum of that step's problem (state and last input read from the controller). The first
    step is a cold start (u = 0, no plan); later steps are warm-started from the shifted plan. A
    plan that misses the global optimum must be reported as a local optimum (or a failure); the
    warm steps must reach it at least 80 % of the time."""
    rng = np.random.default_rng(99)
    reached = {"cold": 0, "warm": 0}
    count = {"cold": 0, "warm": 0}
    for trial in range(24):
        m = 1 + trial % 2
        n, ny, Np, Nu = 3, m, 10, 2
        model = random_model(rng, n, m, ny, rho=0.8, split=True)
        model.B[:, m:] = model.B[:, :m] * rng.uniform(0.3, 0.9, m) + 0.1 * rng.standard_normal((n, m))
        wy, wdu, umax = np.ones(ny), np.full(m, 0.05), 1.0
        kw = dict(du_min=-0.5, du_max=0.5) if trial % 3 == 0 else {}
        mpc = Mpc(model, Np, Nu, wy=wy, wu=0.0, wdu=wdu, u_min=-umax, u_max=umax, disturbance="none", **kw)
        x0 = rng.standard_normal(n)
        mpc.reset(x0)
        for k in range(5):
            r = 2 * np.sin(0.7 * k + trial) * np.ones(ny)
            x, u_prev = mpc.state.copy(), mpc.last_input.copy()
            (J_ref, _), cost = orthant_optimum(model, Np, Nu, wy, wdu, x, u_prev, r, umax, kw)
            mpc.step(model.C @ x, r)
            z = mpc.planned_inputs()[:, :Nu].T.ravel()
            J = cost(z)
            assert J >= J_ref - 1e-6 * abs(J_ref) - 1e-12, (trial, k)
            assert np.all(np.abs(z) <= umax + 1e-12)
            ok = J <= J_ref + 1e-6 * abs(J_ref) + 1e-12
            kind = "cold" if k == 0 else "warm"
            count[kind] += 1
            reached[kind] += ok
            if not ok:  # a local optimum of another orthant: the status must not claim more
                assert "local optimum" in mpc.status.message or not mpc.status.success, (trial, k, mpc.status)
    print(f"switched: global optimum reached cold {reached['cold']}/{count['cold']}, "
          f"warm {reached['warm']}/{count['warm']}")
    assert reached["warm"] >= 0.8 * count["warm"]


@pytest.mark.parametrize("solver", ["active_set", "nlopt"])
def test_tiny_time_budget_returns_a_feasible_input_and_says_so(solver):
    rng = np.random.default_rng(3)
    model = random_model(rng, 30, 2, 2)
    mpc = Mpc(model, 40, 10, wy=[1, 0.5], wdu=0.05, u_min=-1, u_max=1, du_min=-0.2, du_max=0.2, time_budget=1e-9,
              solver=solver)
    u = mpc.step(np.zeros(2), [5.0, -5.0])
    s = mpc.status
    assert s.status == MpcSolveStatus.time_budget and not s.success
    assert "time budget" in s.message
    assert np.all(np.isfinite(u)) and np.all(np.abs(u) <= 0.2)
    assert s.constraint_violation <= 0.0


def test_status_predictions_and_reset():
    model = SimpleNamespace(A=[[0.9]], B=[[0.1]], C=[[1.0]], D=[[0.0]], Ts=1.0, input_map="linear")
    mpc = Mpc(model, 15, 3, u_min=-1, u_max=1, wdu=0.01)
    u = mpc.step([0.0], [20.0])
    assert u.shape == (1,) and u[0] == pytest.approx(1.0)   # saturated: 20 is out of reach
    Y, U = mpc.predicted_outputs(), mpc.planned_inputs()
    assert Y.shape == (1, 15) and U.shape == (1, 15)
    # the prediction of the held plan, simulated here: y(j) = 0.1 sum 0.9^i u
    y, yp = 0.0, []
    for j in range(15):
        y = 0.9 * y + 0.1 * U[0, j]
        yp.append(y)
    np.testing.assert_allclose(Y[0], yp, rtol=1e-12, atol=1e-14)
    mpc.reset(u0=[0.5])
    assert mpc.status.status == MpcSolveStatus.not_solved
    with pytest.raises(ValueError, match="u0"):
        mpc.reset(u0=[2.0])


@pytest.mark.parametrize("kw, name", [
    (dict(Np=5, Nu=6), "Nu"), (dict(Np=5, Nu=0), "Nu"), (dict(Np=0, Nu=1), "Np"),
    (dict(Np=5, Nu=2, wy=[-1.0]), "wy"), (dict(Np=5, Nu=2, wy=[1.0, 2.0]), "wy"),
    (dict(Np=5, Nu=2, u_min=1, u_max=0), "u_min"), (dict(Np=5, Nu=2, du_max=0.0), "du_max"),
    (dict(Np=5, Nu=2, wy=0.0, wdu=0.0), "Hessian"), (dict(Np=5, Nu=2, disturbance="kalman"), "disturbance"),
    (dict(Np=5, Nu=2, time_budget=-1), "time_budget"), (dict(Np=5, Nu=2, solver="osqp"), "solver"),
    (dict(Np=5, Nu=2, slack_linear_weight=-1.0), "slack_linear_weight"),
])
def test_bad_input_raises_value_error_naming_the_parameter(kw, name):
    model = SimpleNamespace(A=[[0.9]], B=[[0.1]], C=[[1.0]], D=[[0.0]], Ts=1.0, input_map="linear")
    with pytest.raises(ValueError, match=name):
        Mpc(model, **kw)


def test_bad_model_and_delay_longer_than_the_horizon():
    with pytest.raises(ValueError, match="A, B, C, D, Ts"):
        Mpc(SimpleNamespace(A=[[1.0]]), 5, 1)
    A = np.diag(np.ones(5), -1)
    B = np.eye(6)[:, :1]
    C = np.eye(6)[5:]
    model = SimpleNamespace(A=A, B=B, C=C, D=[[0.0]], Ts=1.0, input_map="linear")
    with pytest.raises(ValueError, match="Np"):
        Mpc(model, 5, 1)
    Mpc(model, 6, 1)


def test_simulate_matches_a_python_loop():
    rng = np.random.default_rng(8)
    model = random_model(rng, 4, 2, 2)
    plant = SimpleNamespace(**vars(model))
    plant.B = model.B * 1.1
    kw = dict(u_min=-2, u_max=2, du_min=-0.3, du_max=0.3)
    y, u = Mpc(model, 12, 3, **kw).simulate(plant, [1.0, -1.0], 60, disturbance=[0.1, 0.0])
    mpc = Mpc(model, 12, 3, **kw)
    x = np.zeros(4)
    for k in range(60):
        yk = plant.C @ x + [0.1, 0.0]
        uk = mpc.step(yk, [1.0, -1.0])
        np.testing.assert_allclose(y[:, k], yk, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(u[:, k], uk, rtol=1e-12, atol=1e-12)
        x = plant.A @ x + plant.B @ uk
    assert fracpp.control.Mpc is Mpc
