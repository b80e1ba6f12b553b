"""Feedback linearization of fractional-order systems (dissertation section 3.4.4) and the
chuck-heater case study of section 5.5 (eqs. 5.9-5.10, figures 5.32-5.33).

The class is ``D^alpha x = f(x) + G(x) u``, ``y = h(x)`` (eqs. 3.84-3.85, Caputo, commensurate
``alpha`` in (0, 2)). :func:`feedback_linearize` returns the linearizing control
``u = s(x) + sigma(x) v`` and the coordinates ``z = T(x)`` that make ``D^alpha z = A z + B v``.
The chain rule does not hold for ``D^alpha`` (eq. 3.87), so only affine ``T`` are exact; the
conditions under which the result is exact (matched nonlinearity, affine output derivatives,
nonsingular decoupling matrix) are checked at the operating region's points and a failing one
raises ``ValueError`` naming it. See ``cpp/include/fracpp/control/linearize.hpp`` for which
quantities are exact and which are the text's approximation.

>>> import numpy as np, fracpp
>>> sys = fracpp.control.affine_fo_system(
...     f=lambda x: [x[1], -np.sin(x[0])], g=lambda x: [0.0, 2 + np.cos(x[0])],
...     h=lambda x: [x[0]], alpha=0.8, n_states=2)
>>> lc = fracpp.control.feedback_linearize(sys, x0=[0, 0], points=[[1, 0], [-1, 1]])
>>> lc.relative_degree, lc.evaluate([0.3, 0.0], [1.0])   # (v + sin x1) / (2 + cos x1)
"""
import numpy as np

from .. import _core
from .._validate import choice, matrix, real, vector
from .block import _controller, _options

__all__ = ["affine_fo_system", "jacobian_linearization", "LinearizingControl", "LinearizedResponse",
           "feedback_linearize", "StaticInverse", "static_inverse", "hammerstein_inverse",
           "ChuckHeaterLinearization", "linearize_chuck_heater", "gain_compensation",
           "CompensatedLoopResult", "compensated_loop"]


def affine_fo_system(f, g, h, alpha, n_states, f_jacobian=None, h_jacobian=None):
    """The system ``D^alpha x = f(x) + G(x) u``, ``y = h(x)`` of eqs. 3.84-3.85.

    Parameters
    ----------
    f, g, h : callable
        ``f(x) -> (n,)``, ``g(x) -> (n, p)`` (``(n,)`` for one input), ``h(x) -> (m,)``; ``x`` is a
        float array of ``n_states`` entries. Called from C++ with the GIL held.
    alpha : float
        Caputo order in (0, 2).
    n_states : int
    f_jacobian, h_jacobian : callable, optional
        ``df/dx (n, n)`` and ``dh/dx (m, n)``; otherwise central differences.

    Returns
    -------
    AffineFoSystem (a bound class with ``alpha``, ``n_states``, ``n_inputs``, ``n_outputs``).
    """
    n = int(n_states)
    if n < 1:
        raise ValueError(f"n_states must be >= 1, got {n_states}")
    probe = np.zeros(n)
    gx = np.asarray(g(probe), dtype=float)
    p = 1 if gx.ndim == 1 else gx.shape[1]
    m = np.asarray(h(probe), dtype=float).size
    return _core.AffineFoSystem(f, g, h, real(alpha, "alpha"), n, p, m, f_jacobian, h_jacobian)


def jacobian_linearization(system, x0, u0):
    """The Jacobian (tangential) linearization of eqs. 3.88-3.89 at ``(x0, u0)``: a bound
    ``JacobianLinearization`` with ``A, B, C, x0, u0, y0, residual``."""
    return _core.jacobian_linearization(system, vector(x0, "x0"), vector(u0, "u0"))


class LinearizedResponse:
    """Response of a linearized closed loop: ``time``, ``outputs`` (m, N), ``states`` (n, N);
    unpacks as ``t, y``."""

    def __init__(self, time, states, outputs):
        self.time, self.states, self.outputs = time, states, outputs

    def __iter__(self):
        return iter((self.time, self.outputs))


class LinearizingControl:
    """The linearizing control ``u = s(x) + sigma(x) v`` and the affine ``z = T(x)`` of
    :func:`feedback_linearize`.

    Attributes: ``kind`` ("input_state" or "input_output"), ``relative_degree``, the linear
    system ``A, B, C, y_offset`` on the first ``linear_dimension`` coordinates of ``z``,
    ``transform_matrix`` and ``transform_offset`` (``z = Tm x + c``), ``x0``, ``u0``,
    ``max_residual`` (the largest relative residual of the checked conditions),
    ``min_rank_ratio``.
    """

    def __init__(self, c):
        self._c = c

    def __getattr__(self, name):
        if name in ("kind", "relative_degree", "linear_dimension", "A", "B", "C", "y_offset", "transform_matrix",
                    "transform_offset", "x0", "u0", "max_residual", "min_rank_ratio", "alpha"):
            value = getattr(self._c, name)
            return np.asarray(value) if isinstance(value, np.ndarray) else value
        raise AttributeError(name)

    def evaluate(self, x, v):
        """``u = s(x) + sigma(x) v`` (ValueError where G(x) or E(x) is singular)."""
        return np.asarray(self._c.evaluate(vector(x, "x"), vector(v, "v")))

    def s(self, x):
        return np.asarray(self._c.s(vector(x, "x")))

    def sigma(self, x):
        return np.asarray(self._c.sigma(vector(x, "x")))

    def transform(self, x):
        """``z = T(x)``."""
        return np.asarray(self._c.transform(vector(x, "x")))

    def inverse_transform(self, z):
        return np.asarray(self._c.inverse_transform(vector(z, "z")))

    def simulate(self, timepts, x0, reference=0.0, K=None, memory="bounded"):
        """Simulate the system under ``u = s(x) + sigma(x) (r - K z_lin)`` with
        :class:`fracpp.FractionalStepper` (equally spaced ``timepts`` from 0).

        Parameters
        ----------
        timepts : array_like
            Equally spaced times starting at 0.
        x0 : array_like
            Initial state.
        reference : float or array_like
            ``r`` per input, scalar, ``(p,)`` or ``(p, N)``.
        K : array_like, optional
            ``(p, linear_dimension)`` state feedback on the linear coordinates (default 0).
        """
        t = vector(timepts, "timepts", scalar=False)
        if t.size < 2 or t[0] != 0.0 or not np.allclose(np.diff(t), t[1] - t[0], rtol=1e-9, atol=0.0):
            raise ValueError("timepts must be equally spaced from 0 with at least 2 points")
        p = self.B.shape[1]
        r = np.asarray(reference, dtype=float)
        if r.ndim == 1:
            if r.size != p:
                raise ValueError(f"reference must be a scalar, ({p},) or ({p}, {t.size}), got shape {r.shape}")
            r = r.reshape(-1, 1)
        if r.ndim > 2 or (r.ndim == 2 and r.shape not in ((p, 1), (p, t.size))):
            raise ValueError(f"reference must be a scalar, ({p},) or ({p}, {t.size}), got shape {r.shape}")
        r = np.broadcast_to(r, (p, t.size))
        k = np.zeros((p, self.linear_dimension)) if K is None else matrix(K, "K")
        xs, ys = self._c.simulate(float(t[1] - t[0]), np.ascontiguousarray(r), vector(x0, "x0"), k,
                                  choice(memory, ("bounded", "full"), "memory"))
        return LinearizedResponse(t, np.asarray(xs), np.asarray(ys))

    def __repr__(self):
        return (f"LinearizingControl(kind={self.kind!r}, relative_degree={list(self.relative_degree)}, "
                f"linear_dimension={self.linear_dimension}, max_residual={self.max_residual:.3g})")


def feedback_linearize(system, x0, points=None, kind="input_output", A=None, tol=1e-6, rank_tol=1e-9):
    """Feedback-linearize ``system`` around ``x0`` (section 3.4.4).

    Parameters
    ----------
    system : AffineFoSystem
        From :func:`affine_fo_system`.
    x0 : array_like
        The operating point (input-state: an equilibrium for some constant input).
    points : array_like, optional
        ``(N, n)`` points of the operating region where the conditions are checked.
    kind : {"input_output", "input_state"}
        Input-output (definition 21: relative degrees, ``y_j^(r_j) = v_j``) or input-state
        (theorem 4: ``z = x - x0``, ``D^alpha z = A z + B v`` with ``B = G(x0)``).
    A : array_like, optional
        Input-state target matrix (default: the Jacobian linearization at ``(x0, u0)``).
    tol, rank_tol : float
        Relative tolerance of the condition checks and smallest admissible singular-value ratio.

    Returns
    -------
    LinearizingControl
        ``ValueError`` names a failing condition (e.g. "relative degree of output 0 is not
        defined", "the decoupling matrix E(x) is singular", "not affine ... chain rule").
    """
    kind = choice(kind, ("input_output", "input_state"), "kind")
    x0 = vector(x0, "x0")
    pts = np.zeros((x0.size, 0)) if points is None else matrix(points, "points", cols=x0.size).T
    if kind == "input_state":
        a = None if A is None else matrix(A, "A", rows=x0.size, cols=x0.size)
        c = _core.input_state_linearize(system, x0, np.ascontiguousarray(pts), real(tol, "tol"),
                                        real(rank_tol, "rank_tol"), a)
    else:
        if A is not None:
            raise ValueError("A is an input-state option; input-output linearization gives the chain form")
        c = _core.input_output_linearize(system, x0, np.ascontiguousarray(pts), real(tol, "tol"),
                                         real(rank_tol, "rank_tol"))
    return LinearizingControl(c)


class StaticInverse:
    """``u = N^-1(w)`` of a strictly monotone static map on ``[u_min, u_max]`` (Brent's method
    in a tabulated bracket; ``w`` outside the image is clamped: the saturation)."""

    def __init__(self, c):
        self._c = c

    u_min = property(lambda self: self._c.u_min)
    u_max = property(lambda self: self._c.u_max)
    w_min = property(lambda self: self._c.w_min)
    w_max = property(lambda self: self._c.w_max)

    def __call__(self, w):
        a = np.asarray(w, dtype=float)
        out = np.asarray(self._c(np.ascontiguousarray(a.reshape(-1))))
        return out.reshape(a.shape) if a.ndim else float(out[0])

    def map(self, u):
        a = np.asarray(u, dtype=float)
        out = np.array([self._c.map(float(x)) for x in a.reshape(-1)])
        return out.reshape(a.shape) if a.ndim else float(out[0])


def static_inverse(map, u_min, u_max, grid=200):
    """The inverse of a strictly monotone ``map`` on ``[u_min, u_max]`` (ValueError if it is
    not monotone on the ``grid``)."""
    return StaticInverse(_core.StaticInverse(map, real(u_min, "u_min"), real(u_max, "u_max"), int(grid)))


def hammerstein_inverse(model):
    """The inverse of an identified Hammerstein model's static map (piecewise linear through its
    nodes), evaluated in C++: the linearizing input ``u = y_ss^-1(v)`` of that model."""
    return StaticInverse(_core.hammerstein_inverse(model.u_nodes, model.y_nodes))


class ChuckHeaterLinearization:
    """The chuck heater's linearizing control (section 5.5): ``u(v) = N^-1(y0 + 10 + v)`` with
    ``N(u) = phi((-0.016 u + 3.6) u)``, so that ``D^0.5 (y - y0) = (-(y - y0) + v) / 21`` and the
    steady state is ``y = y0 + v`` over ``[v_min, v_max]``. ``control`` is the affine part (a
    :class:`LinearizingControl`), ``inverse`` the static map's inverse."""

    def __init__(self, c):
        self._c = c
        self.control = LinearizingControl(c.control)
        self.inverse = StaticInverse(c.inverse)

    y0 = property(lambda self: self._c.y0)
    v_min = property(lambda self: self._c.v_min)
    v_max = property(lambda self: self._c.v_max)

    def input(self, v):
        """``u`` for the transformed input(s) ``v``."""
        a = np.asarray(v, dtype=float)
        out = np.asarray(self._c.input(np.ascontiguousarray(a.reshape(-1))))
        return out.reshape(a.shape) if a.ndim else float(out[0])


def linearize_chuck_heater(y0=0.0, u_limits=(0.0, 100.0), power_limits=(0.0, 200.0)):
    """The linearizing control of the chuck heater of eqs. 5.9-5.10 (the true model), see
    :class:`ChuckHeaterLinearization`."""
    return ChuckHeaterLinearization(_core.linearize_chuck_heater(real(y0, "y0"), real(u_limits[0], "u_min"),
                                                                 real(u_limits[1], "u_max"),
                                                                 real(power_limits[0], "power_min"),
                                                                 real(power_limits[1], "power_max")))


def gain_compensation(gains, kind, v):
    """The static gain compensation ``u = c(v)`` of figure 5.33 from a gain table
    (:class:`fracpp.identify.NonlinearGains`): ``kind`` "relative" ``u_l + (v - T_l) / K_r(v)``,
    "absolute" ``u_l + (v - T_l) / K_a``, "potential" ``u_h - (T_h - v) / K_p(v)``."""
    kind = choice(kind, ("relative", "absolute", "potential"), "kind")
    a = np.asarray(v, dtype=float)
    out = np.asarray(_core.gain_compensation(gains._c, kind, np.ascontiguousarray(a.reshape(-1))))
    return out.reshape(a.shape) if a.ndim else float(out[0])


class CompensatedLoopResult:
    """A set-point run: ``time``, ``reference``, ``outputs``, ``inputs``, ``pi_outputs`` (v for
    the linearizing compensation), ``segment_start`` and ``metrics`` (one StepMetrics per
    set-point segment: ``iae``, ``overshoot`` (%), ``settling_time`` (s, 2 % band of the step),
    ...). Unpacks as ``t, y``."""

    def __init__(self, r):
        self.time = np.asarray(r.t)
        self.reference = np.asarray(r.reference)
        self.outputs = np.asarray(r.output)
        self.inputs = np.asarray(r.input)
        self.pi_outputs = np.asarray(r.pi_output)
        self.segment_start = np.asarray(r.segment_start)
        self.metrics = list(r.metrics)

    def __iter__(self):
        return iter((self.time, self.outputs))


def compensated_loop(plant, C, reference, compensation="linearizing", inverse=None, gains=None,
                     gain_kind="relative", u_limits=(0.0, 100.0), antiwindup="back_calculation"):
    """Run an FO-PI with the compensation of the static nonlinearity on a chuck heater
    (:class:`fracpp.identify.ChuckHeater`, in its present state) over ``reference`` samples.

    ``compensation="linearizing"``: the FO-PI acts in v (limits: the inverse's image) and
    ``u = inverse(v)`` (a :class:`StaticInverse`, e.g. :func:`hammerstein_inverse`).
    ``compensation="gain_scheduled"``: the FO-PI acts on ``e / K(r)`` with the gain of
    ``gains`` (:class:`fracpp.identify.NonlinearGains`) of ``gain_kind`` at the set point, its
    output is ``u`` in ``u_limits``. The loop runs in C++. Returns :class:`CompensatedLoopResult`.
    """
    compensation = choice(compensation, ("linearizing", "gain_scheduled"), "compensation")
    opts = _options(plant.dt, u_min=u_limits[0], u_max=u_limits[1], antiwindup=antiwindup)
    r = _core.run_compensated_loop(_controller(C), opts, compensation, None if inverse is None else inverse._c,
                                   None if gains is None else gains._c, choice(gain_kind, ("relative", "absolute",
                                                                                          "potential"), "gain_kind"),
                                   plant._c, vector(reference, "reference", scalar=False))
    return CompensatedLoopResult(r)


class LinearizationStudy:
    """Result of :func:`run_linearization_study`: ``fit`` (the Hammerstein fit), ``static``
    (one row per compensation: ``method``, ``max_deviation``, ``line_deviation`` in % of the
    output range), ``dynamic_deviation`` (max |y - G v| of figure 5.32's run), ``controller``
    (the FO-PI), ``loops`` (``{"linearizing": CompensatedLoopResult, "gain_scheduled": ...}``),
    ``files`` (written paths)."""

    def __init__(self, fit, static, dynamic_deviation, controller, loops, files):
        self.fit, self.static, self.dynamic_deviation = fit, static, dynamic_deviation
        self.controller, self.loops, self.files = controller, loops, files

    def table_markdown(self):
        """The static and closed-loop tables in Markdown."""
        lines = ["| compensation | max deviation from y = v (% of range) | deviation from the best line (%) |",
                 "|---|---|---|"]
        lines += [f"| {r['method']} | {r['max_deviation']:.3f} | {r['line_deviation']:.3f} |" for r in self.static]
        lines += ["", "| set point | FL: IAE | FL: overshoot (%) | FL: settling (s) | GS: IAE | GS: overshoot (%) "
                  "| GS: settling (s) |", "|---|---|---|---|---|---|---|"]
        fl, gs = self.loops["linearizing"], self.loops["gain_scheduled"]
        for k, start in enumerate(fl.segment_start):
            a, b = fl.metrics[k], gs.metrics[k]
            lines.append(f"| {fl.reference[start]:.0f} | {a.iae:.1f} | {a.overshoot:.2f} | {a.settling_time:.0f} | "
                         f"{b.iae:.1f} | {b.overshoot:.2f} | {b.settling_time:.0f} |")
        return "\n".join(lines)


def run_linearization_study(out="out/linearization", *, omega_c=0.05, phase_margin=60.0, hold=800.0):
    """The feedback-linearization study of section 5.5 on the chuck heater (eqs. 5.9-5.10).

    1. Identification: a stair experiment (6 levels over u in [0, 100] %, 2500 s each, dt = 10 s)
       on the "true" :class:`fracpp.identify.ChuckHeater` and a Hammerstein fit.
    2. The steady-state y-v maps (figure 5.33) of: the linearizing control through the model
       (eq. 5.9 inverted), the linearizing control of the identified model, the Jacobian
       (tangent) linearization at u0 = 50 %, and the K_r / K_a / K_p gain compensations of the
       identified tables, each as the deviation from y = v over the range.
    3. Figure 5.32: the linearized process driven by a stair in v against the linear model.
    4. Closed loop: an FO-PI tuned by :func:`fracpp.control.tune_fopi` (``omega_c``,
       ``phase_margin``, flat phase) on the identified unit-gain linear part, with the identified
       model's inverse (feedback linearization) against the same FO-PI gain-scheduled by K_r at
       the set point, on the true process with u saturated to [0, 100] %, set points across the
       range held ``hold`` s each; IAE / overshoot / settling per set point.

    Writes ``yv_maps.png``, ``linearized_response.png``, ``closed_loop.png`` and ``report.md``
    under ``out``. Returns :class:`LinearizationStudy`.
    """
    import pathlib

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .. import identify
    from .tuning import tune_fopi

    folder = pathlib.Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    dt_id = 10.0
    u_id = identify.stair_input(0.0, 100.0, 5, 250)
    h = identify.chuck_heater(dt=dt_id)
    y_id = np.r_[h.output, h.run(u_id[:-1])]
    fit = identify.fit_hammerstein(dt_id * np.arange(u_id.size), u_id, y_id, alpha_grid=np.arange(0.3, 0.95, 0.1))
    if not fit.success:
        raise RuntimeError(f"the Hammerstein fit failed: {fit.message}")
    model = fit.model

    true = identify.chuck_heater()
    lin = linearize_chuck_heater()
    inv = hammerstein_inverse(model)
    v = np.linspace(lin.v_min, lin.v_max, 401)
    u0, du = 50.0, 1e-3
    slope = (true.power(u0 + du) - true.power(u0 - du)) / (2 * du)
    y0 = true.static_output(u0)
    inputs = {
        "feedback linearization (model, eq. 5.9 inverted)": lin.input(v),
        "feedback linearization (identified Hammerstein model)": inv(v),
        "Jacobian linearization at u0 = 50 %": np.clip(u0 + (v - y0) / slope, 0.0, 100.0),
        "K_r gain compensation (eq. 3.79)": gain_compensation(model.gains, "relative", v),
        "K_a gain compensation (eq. 3.81)": gain_compensation(model.gains, "absolute", v),
        "K_p gain compensation (eq. 3.82)": gain_compensation(model.gains, "potential", v),
    }
    span = lin.v_max - lin.v_min
    static, curves = [], {}
    for name, u in inputs.items():
        y = true.static_output(u)
        line = np.polyval(np.polyfit(v, y, 1), v)
        static.append({"method": name, "max_deviation": 100 * np.max(np.abs(y - v)) / span,
                       "line_deviation": 100 * np.max(np.abs(y - line)) / span})
        curves[name] = y

    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(v, true.static_output(np.clip((v + 10) / 2, 0, 100)), "k", lw=2, label="uncompensated, u = (v + 10) / 2")
    for name, y in curves.items():
        ax.plot(v, y, label=name)
    ax.set_xlabel("transformed input v")
    ax.set_ylabel("steady-state output y")
    ax.set_title("y-v relation of the compensations (cf. figure 5.33)")
    ax.legend(fontsize=7)
    ax.grid(True)
    files = [folder / "yv_maps.png"]
    fig.savefig(files[-1], dpi=120)
    plt.close(fig)

    dt = 1.0
    levels = np.array([0.0, 40.0, 80.0, 120.0, 160.0, 190.0])
    v_stair = np.repeat(levels, int(hold / dt))
    plant = identify.chuck_heater(dt=dt, u0=lin.input(levels[0]))
    y_lin = np.r_[plant.output, plant.run(lin.input(v_stair[:-1]))]
    linear = identify.HammersteinModel([lin.v_min, lin.v_max], [lin.v_min, lin.v_max], T=21.0, alpha=0.5)
    y_ref = linear.simulate(v_stair, dt)
    dynamic_deviation = float(np.max(np.abs(y_lin - y_ref)))
    tt = dt * np.arange(v_stair.size)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(tt, v_stair, "k--", label="v")
    ax.plot(tt, y_lin, label="chuck heater under the linearizing control")
    ax.plot(tt, y_ref, ":", label="linear model D^0.5 y = (v - y) / 21")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("y")
    ax.set_title("Linearized system's response to the transformed input (cf. figure 5.32)")
    ax.legend(fontsize=8)
    ax.grid(True)
    files.append(folder / "linearized_response.png")
    fig.savefig(files[-1], dpi=120)
    plt.close(fig)

    tuning = tune_fopi(model.linear, omega_c=omega_c, phase_margin=phase_margin)
    if not tuning.success:
        raise RuntimeError(f"tune_fopi failed on the identified linear part: {tuning.message}")
    C = tuning.controller
    setpoints = np.array([20.0, 50.0, 80.0, 110.0, 140.0, 170.0, 130.0, 90.0, 50.0])
    reference = np.repeat(setpoints, int(hold / dt))
    loops = {}
    for comp in ("linearizing", "gain_scheduled"):
        plant = identify.chuck_heater(dt=dt, u0=0.0)
        loops[comp] = compensated_loop(plant, C, reference, compensation=comp, inverse=inv, gains=model.gains)
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    axes[0].plot(loops["linearizing"].time, reference, "k--", label="set point")
    for comp, label in (("linearizing", "FO-PI + feedback linearization"), ("gain_scheduled", "gain-scheduled FO-PI (K_r)")):
        axes[0].plot(loops[comp].time, loops[comp].outputs, label=label)
        axes[1].plot(loops[comp].time, loops[comp].inputs, label=label)
    axes[0].set_ylabel("y")
    axes[1].set_ylabel("u (%)")
    axes[1].set_xlabel("t (s)")
    axes[0].legend(fontsize=8)
    for a in axes:
        a.grid(True)
    axes[0].set_title(f"Closed loop on the true chuck heater ({C!r})", fontsize=8)
    files.append(folder / "closed_loop.png")
    fig.savefig(files[-1], dpi=120)
    plt.close(fig)

    study = LinearizationStudy(fit, static, dynamic_deviation, C, loops, files)
    m = model
    text = (f"# Feedback linearization of the chuck heater (section 5.5)\n\n"
            f"Identified Hammerstein model: T = {m.T:.4g}, alpha = {m.alpha:.4g}, L = {m.L:.4g}, "
            f"{m.u_nodes.size} static-map nodes (true: T = 21, alpha = 0.5, L = 0).\n\n"
            f"Steady-state y-v maps over v in [{lin.v_min:.0f}, {lin.v_max:.0f}] (true process):\n\n"
            + study.table_markdown()
            + f"\n\nFigure 5.32 analogue: max |y - G v| = {dynamic_deviation:.3g} over the stair run.\n"
            f"FO-PI: {C!r}, tuned with omega_c = {omega_c}, phase margin = {phase_margin} deg, flat phase.\n")
    files.append(folder / "report.md")
    files[-1].write_text(text)
    return study


__all__ += ["LinearizationStudy", "run_linearization_study"]
