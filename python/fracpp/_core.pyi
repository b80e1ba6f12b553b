"""
fracpp's C++ core. Private: import fracpp instead.
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['AffineFoSystem', 'AntiWindup', 'BlockRealization', 'COMPANION_MAX_DEGREE', 'ChuckHeater', 'ChuckHeaterLinearization', 'CommensurateOrder', 'CommensurateRealization', 'CompensatedLoopRun', 'CostResponse', 'DecentralizedDesign', 'Decoupler', 'DecouplerFilter', 'DecouplerFilterStatus', 'DecouplerMethod', 'DecouplerStructure', 'DenseQpResult', 'DenseQpStatus', 'DiscreteTf', 'ElementFilter', 'EscResponse', 'FeedbackLoop', 'FirFilter', 'FirstSheetRoots', 'FoPid', 'FoPidBlock', 'FoPidBlockOptions', 'FoPidBlockStatus', 'FoPidForm', 'FoRoots', 'FodeResult', 'Fopdt', 'FopdtEstimate', 'Fotf', 'FotfSum', 'FractionalApprox', 'FrequencySpecs', 'HeldFractionalIntegral', 'Ilc', 'IlcConvergence', 'IlcOptions', 'IlcRun', 'IlcStatus', 'IntegerFopdt', 'InvariantPhaseMarginDesign', 'InverseLaplaceMethod', 'InverseLaplaceResult', 'JacobianLinearization', 'LimitCycle', 'LinearFodeResult', 'LinearizingControl', 'LoopCost', 'LoopResponse', 'LoopSignal', 'LoopSimulation', 'LoopStability', 'LoopTransfer', 'MatchingOptimum', 'MimoFeedbackLoop', 'MimoLoopResponse', 'Mpc', 'MpcModel', 'MpcSolveStatus', 'MpcStatus', 'MultitermResult', 'NonlinearGains', 'OptimalTuning', 'PELTIER_MAX_FRAME', 'PELTIER_MAX_PAYLOAD', 'PELTIER_PROTOCOL_VERSION', 'PeakGain', 'PeltierClient', 'PeltierCrcError', 'PeltierDiagnostics', 'PeltierEmulator', 'PeltierError', 'PeltierFaultError', 'PeltierFrameDecoder', 'PeltierSample', 'PeltierStatusError', 'PeltierTimeoutError', 'PeltierVersionError', 'PlasmaCaseOptions', 'PlasmaEscResult', 'PlasmaMatchingCase', 'RealizationReport', 'RealizedElement', 'RelayBlock', 'RelayParameters', 'ResponseKind', 'RgaPairing', 'RootLocus', 'RootMethod', 'RuleTuning', 'SinusoidalEsc', 'SlidingModeEsc', 'SosFilter', 'SpecCheck', 'StabilityMargins', 'StabilityMethod', 'StabilityResult', 'StaticInverse', 'StepMetrics', 'TfMatrix', 'TimeResponse', 'TuningResult', 'Zpk', 'aic', 'amigo', 'analyze_limit_cycle', 'analyze_limit_cycle_at', 'approximation_error_continuous', 'approximation_error_discrete', 'batch_markov_parameters', 'carlson', 'causal_convolution', 'cfe', 'chuck_heater_system', 'cobs_decode', 'cobs_encode', 'commensurate_realization', 'cost_time_grid', 'crc16_ccitt_false', 'criterion_value', 'decoupler', 'default_times', 'dense_qp_solve', 'encode_frame', 'evaluate_loop_cost', 'evaluate_specs', 'first_sheet_poles', 'first_sheet_roots', 'fit_hammerstein', 'fit_model', 'fmigo', 'fopdt', 'fopdt_from_fotf', 'fopdt_from_points', 'fopdt_response', 'fopid', 'forced_response', 'fotf_commensurate_order', 'fotf_delayed_sum', 'fotf_feedback', 'fotf_frequency_response', 'fotf_pole_roots', 'fotf_root_locus', 'fotf_stability', 'fotf_stability_margins', 'fotf_sum_frequency_response', 'fotf_zero_roots', 'frac_derivative', 'frac_integral', 'fractional_kernel_soe', 'gain_compensation', 'gain_input', 'gl_fir', 'grunwald_letnikov_weights', 'hammerstein_inverse', 'hammerstein_simulate', 'ilc_convergence', 'ilc_iteration_matrix', 'impulse_response', 'input_output_linearize', 'input_state_linearize', 'integer_fopdt', 'invariant_phase_margin_design', 'invert_laplace_fo', 'irid', 'jacobian_linearization', 'lagrange_fractional_delay', 'levy_pso', 'linearize_chuck_heater', 'lubich_weights', 'mantegna_sigma', 'matching_input_impedance', 'matching_load_power', 'matching_reflection', 'matsuda', 'mittag_leffler_complex', 'mittag_leffler_derivative_complex', 'mittag_leffler_derivative_real', 'mittag_leffler_matrix_complex', 'mittag_leffler_matrix_real', 'mittag_leffler_real', 'model_response', 'model_step_response', 'mpc_model_from_fode', 'mpc_model_from_fotf', 'mpc_model_from_state_space', 'mpc_model_from_tf_matrix', 'mpc_model_switched', 'nlopt_version', 'optimal_capacitance', 'optimize_fopid', 'order_indices', 'oustaloup', 'parameter_names', 'pd_power', 'physical_violation', 'pi_power', 'plasma_impedance', 'plasma_power_sweep', 'prbs', 'product_integration_weights', 'realize_element', 'refine_fopdt', 'refined_oustaloup', 'relay_describing_function', 'relay_describing_function_phase', 'relay_experiment_fotf', 'relay_experiment_source', 'rga_frequency', 'rga_gains', 'rga_pairing', 'rga_pairing_system', 'rga_static', 'run_compensated_loop', 'run_esc', 'run_ilc', 'run_plasma_esc', 'sheet_preimages', 'simc', 'simplified_decoupler', 'simulate_loop', 'simulate_rational', 'simulate_rational_callable', 'sos_frequency_response', 'ss_controllability_gramian', 'ss_controllability_matrix', 'ss_observability_gramian', 'ss_observability_matrix', 'ss_step_response', 'stair_input', 'stair_levels', 'step_metrics', 'step_response', 'sundials_version', 'talbot_contour', 'tf_to_sos', 'tune_decentralized', 'tune_fopi', 'tune_fopi_from_relay', 'tune_fopid', 'tustin_sos', 'validate_times', 'version', 'zpk_to_sos']
class PeltierError(RuntimeError):
    """
    Base of the Peltier host errors (link, protocol, device).
    """
class PeltierTimeoutError(PeltierError):
    pass
class PeltierCrcError(PeltierError):
    pass
class PeltierVersionError(PeltierError):
    pass
class PeltierStatusError(PeltierError):
    """
    The device answered with a non-ok status; .status is its code.
    """
    status = None
class PeltierFaultError(PeltierError):
    """
    A latched device fault (interlock); .fault_bits holds the device's fault code.
    """
    fault_bits = None
class Zpk:
    """
    Continuous zero-pole-gain model (private; use fracpp.Zpk).
    """
    def __init__(self, zeros: typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"], poles: typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"], gain: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def dc_gain(self) -> float:
        ...
    def evaluate(self, s: typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    def frequency_response(self, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    def inverse(self) -> Zpk:
        ...
    def is_minimum_phase(self) -> bool:
        ...
    def is_proper(self) -> bool:
        ...
    def is_stable(self) -> bool:
        ...
    def magnitude(self, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    def phase(self, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    def to_state_space(self) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]]:
        ...
    @property
    def gain(self) -> float:
        ...
    @property
    def poles(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    @property
    def zeros(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
class DiscreteTf:
    """
    Discrete transfer function in z^-1 (private; use fracpp.DiscreteTf).
    """
    def __init__(self, num: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], den: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def frequency_response(self, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    def is_fir(self) -> bool:
        ...
    def is_minimum_phase(self) -> bool:
        ...
    def is_stable(self) -> bool:
        ...
    def poles(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    def zeros(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    @property
    def den(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def num(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class SosFilter:
    """
    Real-time second-order-section filter (private; use fracpp.SosFilter).
    """
    def __init__(self, sos: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"]) -> None:
        ...
    def process_block(self, x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    def process_sample(self, sample: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def reset(self) -> None:
        ...
    @property
    def n_sections(self) -> int:
        ...
    @property
    def sos(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
class FirFilter:
    """
    Real-time FIR filter (private; use fracpp.FirFilter).
    """
    def __init__(self, taps: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> None:
        ...
    def process_block(self, x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    def process_sample(self, sample: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def reset(self) -> None:
        ...
    @property
    def taps(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class FodeResult:
    """
    Outcome of solve_fode; unpacks as ``t, y``.
    
    t : (n_times,) grid points (the steps computed before a failure when ``success`` is False);
    y : (n_states, n_times) solution; success : False when the solve stopped early (Newton not
    converging, non-finite or diverging values); message : the reason, naming the step and time on
    failure; status : 0 on success, -1 otherwise; nfev, njev : right-hand-side evaluations (finite
    differences included) and Jacobian calls; newton_iterations, max_newton_iterations : Newton
    iterations in total and in the worst step.
    """
    def __iter__(self) -> collections.abc.Iterator:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def max_newton_iterations(self) -> int:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def newton_iterations(self) -> int:
        ...
    @property
    def nfev(self) -> int:
        ...
    @property
    def njev(self) -> int:
        ...
    @property
    def status(self) -> int:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def y(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
class LinearFodeResult:
    """
    Response of solve_linear_fode and linear_fode_exact;
    unpacks as ``t, y``.
    
    t (alias time) : (n_times,); x (alias states) : (n_states, n_times); y (alias outputs) :
    (n_outputs, n_times), C x + D u; success; message.
    """
    def __iter__(self) -> collections.abc.Iterator:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def outputs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def states(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def time(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def x(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def y(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
class MultitermResult:
    """
    Solution of solve_multiterm; unpacks as ``t, y`` (both 1-D); success, message.
    """
    def __iter__(self) -> collections.abc.Iterator:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def y(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class _FractionalStepper:
    @typing.overload
    def __init__(self, A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], B: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], C: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], D: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], alpha: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], dt: typing.SupportsFloat | typing.SupportsIndex, memory: str, tol: typing.SupportsFloat | typing.SupportsIndex, window: typing.SupportsInt | typing.SupportsIndex, horizon_steps: typing.SupportsFloat | typing.SupportsIndex, max_iterations: typing.SupportsInt | typing.SupportsIndex, newton_tol: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __init__(self, rhs: collections.abc.Callable, n_states: typing.SupportsInt | typing.SupportsIndex, n_inputs: typing.SupportsInt | typing.SupportsIndex, alpha: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], output: typing.Any, n_outputs: typing.SupportsInt | typing.SupportsIndex, jac: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex, memory: str, tol: typing.SupportsFloat | typing.SupportsIndex, window: typing.SupportsInt | typing.SupportsIndex, horizon_steps: typing.SupportsFloat | typing.SupportsIndex, max_iterations: typing.SupportsInt | typing.SupportsIndex, newton_tol: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def _time_per_step(self, n_steps: typing.SupportsInt | typing.SupportsIndex) -> float:
        ...
    @typing.overload
    def reset(self) -> None:
        ...
    @typing.overload
    def reset(self, x0: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], dx0: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> None:
        ...
    def run(self, u: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    def state(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    def step(self, u: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def failed(self) -> bool:
        ...
    @property
    def memory_bytes(self) -> int:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def n_inputs(self) -> int:
        ...
    @property
    def n_modes(self) -> int:
        ...
    @property
    def n_outputs(self) -> int:
        ...
    @property
    def n_states(self) -> int:
        ...
    @property
    def steps_taken(self) -> int:
        ...
class Fotf:
    """
    Fractional-order transfer function with delay (private; use fracpp.Fotf).
    """
    @staticmethod
    def constant(gain: typing.SupportsFloat | typing.SupportsIndex) -> Fotf:
        ...
    @staticmethod
    def parse(text: str) -> Fotf:
        ...
    @staticmethod
    def s() -> Fotf:
        ...
    def __add__(self, arg0: Fotf) -> Fotf:
        ...
    def __init__(self, num_coeffs: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], num_exponents: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], den_coeffs: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], den_exponents: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], delay: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def __mul__(self, arg0: Fotf) -> Fotf:
        ...
    def __neg__(self) -> Fotf:
        ...
    def __sub__(self, arg0: Fotf) -> Fotf:
        ...
    def __truediv__(self, arg0: Fotf) -> Fotf:
        ...
    def dc_gain(self) -> float:
        ...
    def evaluate(self, s: typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    def high_frequency_gain(self) -> float:
        ...
    def is_proper(self) -> bool:
        ...
    def is_strictly_proper(self) -> bool:
        ...
    def is_zero(self) -> bool:
        ...
    def pow(self, exponent: typing.SupportsFloat | typing.SupportsIndex) -> Fotf:
        ...
    def relative_order(self) -> float:
        ...
    def to_string(self) -> str:
        ...
    def with_delay(self, delay: typing.SupportsFloat | typing.SupportsIndex) -> Fotf:
        ...
    def without_delay(self) -> Fotf:
        ...
    @property
    def delay(self) -> float:
        ...
    @property
    def den_coeffs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def den_exponents(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def num_coeffs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def num_exponents(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class FotfSum:
    """
    Exact sum of differently delayed Fotf terms (private; use fracpp.FotfSum).
    """
    def __add__(self, arg0: FotfSum) -> FotfSum:
        ...
    def __init__(self, terms: collections.abc.Sequence[Fotf]) -> None:
        ...
    def __neg__(self) -> FotfSum:
        ...
    def add(self, other: Fotf) -> FotfSum:
        ...
    def div(self, other: Fotf) -> FotfSum:
        ...
    def evaluate(self, s: typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    def is_proper(self) -> bool:
        ...
    def mul(self, other: Fotf) -> FotfSum:
        ...
    def without_delay(self) -> FotfSum:
        ...
    @property
    def delay(self) -> float:
        ...
    @property
    def terms(self) -> list[Fotf]:
        ...
class StabilityMethod:
    """
    How stability() decides (fracpp.stability's method strings).
    
    Members:
    
      automatic
    
      matignon
    
      argument_principle
    """
    __members__: typing.ClassVar[dict[str, StabilityMethod]]
    argument_principle: typing.ClassVar[StabilityMethod]
    automatic: typing.ClassVar[StabilityMethod]
    matignon: typing.ClassVar[StabilityMethod]
    @typing.overload
    def __eq__(self, other: StabilityMethod) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: StabilityMethod) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class RootMethod:
    """
    How first_sheet_roots found the roots.
    
    Members:
    
      companion
    
      search
    """
    __members__: typing.ClassVar[dict[str, RootMethod]]
    companion: typing.ClassVar[RootMethod]
    search: typing.ClassVar[RootMethod]
    @typing.overload
    def __eq__(self, other: RootMethod) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: RootMethod) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class CommensurateOrder:
    """
    Definition 3: exponents k / lambda_.
    """
    @property
    def commensurate(self) -> bool:
        ...
    @property
    def den_degree(self) -> int:
        ...
    @property
    def den_powers(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 1]"]:
        ...
    @property
    def lambda_(self) -> int:
        ...
    @property
    def max_rounding(self) -> float:
        ...
    @property
    def num_degree(self) -> int:
        ...
    @property
    def num_powers(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 1]"]:
        ...
class FirstSheetRoots:
    """
    Roots of sum a_j s^alpha_j; s, on_sheet, on_cut, error aligned (and w for companion).
    """
    def first_sheet(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    @property
    def error(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def lambda_(self) -> int:
        ...
    @property
    def max_error(self) -> float:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def method(self) -> RootMethod:
        ...
    @property
    def on_cut(self) -> list[bool]:
        ...
    @property
    def on_sheet(self) -> list[bool]:
        ...
    @property
    def s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    @property
    def w(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
class FoRoots:
    """
    Poles or zeros of a commensurate Fotf in w = s^(1/lambda_).
    """
    @property
    def first_sheet(self) -> list[bool]:
        ...
    @property
    def lambda_(self) -> int:
        ...
    @property
    def max_error(self) -> float:
        ...
    @property
    def method(self) -> RootMethod:
        ...
    @property
    def s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    @property
    def w(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
class StabilityResult:
    """
    BIBO stability verdict.
    """
    @property
    def error(self) -> float:
        ...
    @property
    def margin_deg(self) -> float:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def method(self) -> str:
        ...
    @property
    def rhp_poles(self) -> int:
        ...
    @property
    def stable(self) -> bool:
        ...
class StabilityMargins:
    """
    Gain and phase margins of a loop.
    """
    @property
    def delay_margin(self) -> float:
        ...
    @property
    def gain_crossover(self) -> float:
        ...
    @property
    def gain_crossovers(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def gain_margin(self) -> float:
        ...
    @property
    def phase_crossover(self) -> float:
        ...
    @property
    def phase_crossovers(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def phase_margin_deg(self) -> float:
        ...
class RootLocus:
    """
    Root locus of den(w) + K num(w) = 0.
    """
    @property
    def asymptote_angles_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def asymptote_angles_w(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def asymptote_centroid_w(self) -> complex:
        ...
    @property
    def gains(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def lambda_(self) -> int:
        ...
    @property
    def on_first_sheet(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, n]"]:
        ...
    @property
    def open_loop_poles_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    @property
    def open_loop_poles_w(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    @property
    def open_loop_zeros_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    @property
    def open_loop_zeros_w(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    @property
    def s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, n]"]:
        ...
    @property
    def w(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, n]"]:
        ...
class InverseLaplaceMethod:
    """
    Members:
    
      talbot
    
      dehoog
    """
    __members__: typing.ClassVar[dict[str, InverseLaplaceMethod]]
    dehoog: typing.ClassVar[InverseLaplaceMethod]
    talbot: typing.ClassVar[InverseLaplaceMethod]
    @typing.overload
    def __eq__(self, other: InverseLaplaceMethod) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: InverseLaplaceMethod) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class InverseLaplaceResult:
    """
    Samples f(t) of an inverse Laplace transform with per-sample error estimates; poles: those whose principal parts were subtracted (talbot).
    """
    @property
    def error_estimate(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def f(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def method(self) -> InverseLaplaceMethod:
        ...
    @property
    def nodes(self) -> int:
        ...
    @property
    def poles(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class TfMatrix:
    """
    n x m matrix of Fotf / FotfSum elements (private; use fracpp.TfMatrix).
    """
    @staticmethod
    def parse(rows: collections.abc.Sequence[collections.abc.Sequence[str]], inputs: collections.abc.Sequence[str] = [], outputs: collections.abc.Sequence[str] = []) -> TfMatrix:
        ...
    def __add__(self, arg0: TfMatrix) -> TfMatrix:
        ...
    def __init__(self, rows: collections.abc.Sequence, inputs: collections.abc.Sequence[str] = [], outputs: collections.abc.Sequence[str] = []) -> None:
        ...
    def __mul__(self, arg0: TfMatrix) -> TfMatrix:
        ...
    def __neg__(self) -> TfMatrix:
        ...
    def __sub__(self, arg0: TfMatrix) -> TfMatrix:
        ...
    def add(self, element: typing.Any) -> TfMatrix:
        ...
    def dc_gain(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    def element(self, i: typing.SupportsInt | typing.SupportsIndex, j: typing.SupportsInt | typing.SupportsIndex) -> typing.Any:
        ...
    def evaluate(self, s: typing.Annotated[numpy.typing.ArrayLike, numpy.complex128]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, n]"]:
        """
        P at every point: (npoints, n * m), row k = P(s_k) row-major.
        """
    def frequency_response(self, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        ...
    def input_index(self, name: str) -> int:
        ...
    def output_index(self, name: str) -> int:
        ...
    def scale(self, element: typing.Any) -> TfMatrix:
        ...
    def select(self, outputs: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], inputs: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]) -> TfMatrix:
        ...
    def to_string(self) -> str:
        ...
    @property
    def input_names(self) -> list[str]:
        ...
    @property
    def ninputs(self) -> int:
        ...
    @property
    def noutputs(self) -> int:
        ...
    @property
    def output_names(self) -> list[str]:
        ...
    @property
    def rows(self) -> list:
        ...
class RgaPairing:
    """
    pairs[k] = (output, input); lambdas their RGA elements; score = sum |lambda - 1|.
    """
    def __repr__(self) -> str:
        ...
    @property
    def all_positive(self) -> bool:
        ...
    @property
    def lambdas(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def pairs(self) -> list[tuple[int, int]]:
        ...
    @property
    def score(self) -> float:
        ...
class DecouplerMethod:
    """
    Members:
    
      ideal
    
      simplified
    
      inverted
    """
    __members__: typing.ClassVar[dict[str, DecouplerMethod]]
    ideal: typing.ClassVar[DecouplerMethod]
    inverted: typing.ClassVar[DecouplerMethod]
    simplified: typing.ClassVar[DecouplerMethod]
    @typing.overload
    def __eq__(self, other: DecouplerMethod) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: DecouplerMethod) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class Decoupler:
    """
    Decoupler design result (private; use fracpp.Decoupler).
    """
    def evaluate(self, s: typing.Annotated[numpy.typing.ArrayLike, numpy.complex128]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, n]"]:
        ...
    @property
    def D(self) -> TfMatrix | None:
        ...
    @property
    def artificial_delays(self) -> dict[str, float]:
        ...
    @property
    def causal(self) -> bool:
        ...
    @property
    def decoupled(self) -> TfMatrix | None:
        ...
    @property
    def direct(self) -> TfMatrix | None:
        ...
    @property
    def exact(self) -> bool:
        ...
    @property
    def feedback(self) -> TfMatrix | None:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def method(self) -> DecouplerMethod:
        ...
    @property
    def proper(self) -> bool:
        ...
class ResponseKind:
    """
    Members:
    
      step
    
      impulse
    
      forced
    """
    __members__: typing.ClassVar[dict[str, ResponseKind]]
    forced: typing.ClassVar[ResponseKind]
    impulse: typing.ClassVar[ResponseKind]
    step: typing.ClassVar[ResponseKind]
    @typing.overload
    def __eq__(self, other: ResponseKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: ResponseKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class TimeResponse:
    """
    Result of step_response, impulse_response and forced_response (private; fracpp.TimeResponse wraps it). outputs: one row per trace (step/impulse: trace i * ninputs + j from input j to output i; forced: one per output), one column per time.
    """
    def __repr__(self) -> str:
        ...
    @property
    def error_estimate(self) -> typing.Any:
        ...
    @property
    def kind(self) -> ResponseKind:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def method(self) -> str:
        ...
    @property
    def ninputs(self) -> int:
        ...
    @property
    def noutputs(self) -> int:
        ...
    @property
    def outputs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def states(self) -> typing.Any:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def time(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class CommensurateRealization:
    """
    Controllable canonical pseudo state space D^alpha x = A x + B u, y = C x + D u.
    """
    @property
    def A(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def B(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def C(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def D(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def alpha(self) -> float:
        ...
    @property
    def lambda_(self) -> int:
        ...
class RelayParameters:
    """
    Relay parameters (private; use fracpp.identify.Relay).
    """
    def __init__(self, kind: str, amplitude: typing.SupportsFloat | typing.SupportsIndex, hysteresis: typing.SupportsFloat | typing.SupportsIndex, delay: typing.SupportsFloat | typing.SupportsIndex, integral_amplitude: typing.SupportsFloat | typing.SupportsIndex, bias: typing.SupportsFloat | typing.SupportsIndex, alpha: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def alpha(self) -> float:
        ...
    @property
    def amplitude(self) -> float:
        ...
    @property
    def bias(self) -> float:
        ...
    @property
    def delay(self) -> float:
        ...
    @property
    def hysteresis(self) -> float:
        ...
    @property
    def integral_amplitude(self) -> float:
        ...
    @property
    def kind(self) -> str:
        ...
class RelayBlock:
    """
    Real-time relay block (private; use fracpp.identify.Relay.block).
    """
    def __init__(self, parameters: RelayParameters, dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def reset(self) -> None:
        ...
    def update(self, error: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def update_at(self, error: typing.SupportsFloat | typing.SupportsIndex, t: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def steps_taken(self) -> int:
        ...
    @property
    def switching_input(self) -> float:
        ...
class LimitCycle:
    """
    Analysed limit cycle (private).
    """
    @property
    def amplitude(self) -> float:
        ...
    @property
    def cycle_amplitudes(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def cycle_periods(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def distortion(self) -> float:
        ...
    @property
    def g(self) -> complex:
        ...
    @property
    def mean_drift(self) -> float:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def n_cycles(self) -> int:
        ...
    @property
    def n_periods(self) -> int:
        ...
    @property
    def noise_level(self) -> float:
        ...
    @property
    def omega(self) -> float:
        ...
    @property
    def period(self) -> float:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def t_end(self) -> float:
        ...
    @property
    def t_start(self) -> float:
        ...
    @property
    def u_amplitude(self) -> float:
        ...
    @property
    def u_distortion(self) -> float:
        ...
    @property
    def u_harmonics(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    @property
    def y_harmonics(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
class FopdtEstimate:
    """
    FOPDT estimate (private; use fracpp.identify.FopdtResult).
    """
    message: str
    success: bool
    def __init__(self) -> None:
        ...
    @property
    def K(self) -> float:
        ...
    @K.setter
    def K(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def L(self) -> float:
        ...
    @L.setter
    def L(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def T(self) -> float:
        ...
    @T.setter
    def T(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def alpha(self) -> float:
        ...
    @alpha.setter
    def alpha(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def delays(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def evaluations(self) -> int:
        ...
    @property
    def omegas(self) -> list[float]:
        ...
    @property
    def points(self) -> list[complex]:
        ...
    @property
    def refined(self) -> bool:
        ...
    @property
    def residual(self) -> float:
        ...
class NonlinearGains:
    """
    Nonlinear gain tables (private; use fracpp.identify.nonlinear_gains).
    """
    def __init__(self, u: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], y: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
    def absolute_at_input(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def potential_at_input(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def potential_at_output(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def relative_at_input(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def relative_at_output(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def static_output(self, arg0: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def absolute(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def potential(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def relative(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def u(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def y(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class ChuckHeater:
    """
    Chuck-heater process (private; use fracpp.identify.chuck_heater).
    """
    def __init__(self, dt: typing.SupportsFloat | typing.SupportsIndex, u0: typing.SupportsFloat | typing.SupportsIndex, power_min: typing.SupportsFloat | typing.SupportsIndex, power_max: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def power(self, u: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def reset(self, u0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def run(self, u: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    def static_output(self, u: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def step(self, u: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def output(self) -> float:
        ...
    @property
    def time(self) -> float:
        ...
class PeltierFrameDecoder:
    """
    The device's and host's streaming frame decoder (bounded buffer, resync on 0x00).
    """
    def __init__(self) -> None:
        ...
    def push(self, data: bytes) -> list:
        """
        Feed bytes; returns the frames completed, each (version, type, seq, payload).
        """
    def reset(self) -> None:
        ...
    @property
    def errors(self) -> int:
        """
        Fragments rejected so far.
        """
    @property
    def last_error(self) -> str:
        """
        Why the last fragment was rejected: none, overflow, cobs, too_short or crc.
        """
class PeltierSample:
    """
    One sample of the board (read-only).
    """
    def __repr__(self) -> str:
        ...
    @property
    def ambient_c(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Die (ambient) temperatures in degC, array (4,); NaN for a sensor never read since boot.
        """
    @property
    def ambient_raw(self) -> tuple:
        ...
    @property
    def applied(self) -> tuple[int, int]:
        ...
    @property
    def armed(self) -> bool:
        ...
    @property
    def counter(self) -> int:
        ...
    @property
    def device_time_ms(self) -> int:
        ...
    @property
    def fault_bits(self) -> int:
        ...
    @property
    def lease_expired(self) -> bool:
        ...
    @property
    def object_c(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Object temperatures in degC, array (4,); NaN for a sensor never read since boot (flag unread).
        """
    @property
    def object_raw(self) -> tuple:
        """
        Object temperatures, raw 0.02 K units.
        """
    @property
    def sensor_flags(self) -> tuple:
        """
        Per sensor: bit 0 ok, 1 read_error, 2 stale, 3 unread (never read since boot), 4 stuck (docs/protocol.md).
        """
    @property
    def sensor_ok(self) -> tuple[bool, bool, bool, bool]:
        """
        Per sensor: the reading is current and trusted (flag ok); use only these in a baseline or a fit.
        """
    @property
    def seq(self) -> int:
        ...
class PeltierDiagnostics:
    """
    The device's link counters since boot and its compile-time safety envelope (DIAGNOSTICS, docs/protocol.md); read-only.
    """
    def __repr__(self) -> str:
        ...
    @property
    def cobs_errors(self) -> int:
        ...
    @property
    def crc_errors(self) -> int:
        ...
    @property
    def decode_errors(self) -> int:
        """
        Fragments the device's decoder dropped, all kinds.
        """
    @property
    def duplicates(self) -> int:
        """
        Repeated commands answered from the reply cache.
        """
    @property
    def envelope_lease_max_ms(self) -> int:
        ...
    @property
    def envelope_stale_max_ms(self) -> int:
        ...
    @property
    def envelope_t_max_c(self) -> float:
        """
        The highest t_max_c a configuration may set, degC.
        """
    @property
    def envelope_t_min_c(self) -> float:
        """
        The lowest t_min_c a configuration may set, degC.
        """
    @property
    def frames_received(self) -> int:
        """
        Valid frames the device decoded (repeats included).
        """
    @property
    def overflow_errors(self) -> int:
        ...
    @property
    def rx_overruns(self) -> int:
        """
        Bytes lost because the device's receive buffer was full.
        """
    @property
    def short_errors(self) -> int:
        ...
class PeltierClient:
    """
    Client of the Peltier board (or its emulator) over a serial port; opens the port exclusively and performs the HELLO handshake.
    """
    def __enter__(self) -> typing.Any:
        ...
    def __exit__(self, *args) -> bool:
        ...
    def __init__(self, port: str, baud: typing.SupportsInt | typing.SupportsIndex = 250000, timeout: typing.SupportsFloat | typing.SupportsIndex = 0.05, retries: typing.SupportsInt | typing.SupportsIndex = 3, boot_wait: typing.SupportsFloat | typing.SupportsIndex = 2.5) -> None:
        ...
    def arm(self) -> None:
        """
        Allow non-zero outputs (PeltierFaultError while a fault is latched).
        """
    def clear_fault(self) -> None:
        """
        Unlatch the faults (PeltierFaultError while a condition still holds).
        """
    def close(self) -> None:
        ...
    def diagnostics(self) -> PeltierDiagnostics:
        """
        DIAGNOSTICS: the device's decode-error counters, repeats and receive overruns since boot, and its safety envelope (PeltierDiagnostics).
        """
    def disarm(self) -> None:
        ...
    def faults(self) -> list:
        ...
    def hello(self) -> dict:
        """
        HELLO: protocol_version, firmware ('1.0.0'), board_id, sensor_address (4), config (dict), reset_cause (str).
        """
    def next_stream_sample(self, timeout: typing.SupportsFloat | typing.SupportsIndex) -> typing.Any:
        """
        The next stream sample, or None after timeout seconds (wall clock).
        """
    def sample(self) -> PeltierSample:
        ...
    def set_and_read(self, u1: typing.SupportsInt | typing.SupportsIndex, u2: typing.SupportsInt | typing.SupportsIndex, lease_ms: typing.SupportsInt | typing.SupportsIndex) -> PeltierSample:
        """
        set_out() and a PeltierSample in one round trip.
        """
    def set_config(self, output_limit: typing.Any = None, slew_limit: typing.Any = None, t_max_c: typing.Any = None, t_min_c: typing.Any = None, lease_min_ms: typing.Any = None, lease_max_ms: typing.Any = None, stale_ms: typing.Any = None) -> dict:
        """
        Changes the given limits (others stay); returns the configuration as applied by the device.
        """
    def set_out(self, u1: typing.SupportsInt | typing.SupportsIndex, u2: typing.SupportsInt | typing.SupportsIndex, lease_ms: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        Set the outputs (-255..255) for lease_ms of device time (the heartbeat); needs arm().
        """
    def stats(self) -> dict:
        ...
    def stream(self, period_ms: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        Device-paced samples every period_ms of device time (0 stops); read them with next_stream_sample().
        """
    @property
    def closed(self) -> bool:
        ...
    @property
    def port(self) -> str:
        ...
class PeltierEmulator:
    """
    The Peltier board emulated on a pseudo-terminal: the firmware core against a simulated FO MIMO plate (dissertation eqs. 5.13-5.14) in a C++ thread.
    """
    def __enter__(self) -> typing.Any:
        ...
    def __exit__(self, *args) -> bool:
        ...
    def __init__(self, speed: typing.SupportsFloat | typing.SupportsIndex = 1.0, seed: typing.SupportsInt | typing.SupportsIndex = 0, ambient_c: typing.SupportsFloat | typing.SupportsIndex = 22.0, noise: bool = True, faults: typing.Any = None, lockstep: bool = False) -> None:
        ...
    def advance(self, seconds: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Lockstep only: run `seconds` of device time and return when the device has handled it (replies and stream frames written).
        """
    def start(self) -> str:
        ...
    def status(self) -> dict:
        ...
    def stop(self) -> None:
        ...
    def true_model(self) -> dict:
        ...
    @property
    def applied(self) -> tuple[int, int]:
        ...
    @property
    def armed(self) -> bool:
        ...
    @property
    def device_time_ms(self) -> int:
        ...
    @property
    def fault_bits(self) -> int:
        ...
    @property
    def lockstep(self) -> bool:
        ...
    @property
    def path(self) -> str:
        ...
    @property
    def running(self) -> bool:
        ...
    @property
    def speed(self) -> float:
        ...
    @property
    def virtual_time(self) -> float:
        """
        Device seconds since start (never restarts).
        """
class FractionalApprox:
    """
    Approximation of each fractional power s^f.
    
    Members:
    
      oustaloup
    
      cfe
    """
    __members__: typing.ClassVar[dict[str, FractionalApprox]]
    cfe: typing.ClassVar[FractionalApprox]
    oustaloup: typing.ClassVar[FractionalApprox]
    @typing.overload
    def __eq__(self, other: FractionalApprox) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: FractionalApprox) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class RealizedElement:
    """
    A Fotf element realized as a discrete filter (dt).
    """
    def frequency_response(self, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    @property
    def delay_samples(self) -> int:
        ...
    @property
    def delay_taps(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def element(self) -> Fotf:
        ...
    @property
    def fractional_delay(self) -> float:
        ...
    @property
    def max_relative_error(self) -> float:
        ...
    @property
    def max_relative_error_with_delay(self) -> float:
        ...
    @property
    def method(self) -> FractionalApprox:
        ...
    @property
    def omega(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def omega_b(self) -> float:
        ...
    @property
    def omega_h(self) -> float:
        ...
    @property
    def prewarp_omega(self) -> float:
        ...
    @property
    def relative_error(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def relative_error_with_delay(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def sos(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def zpk(self) -> Zpk:
        ...
class ElementFilter:
    """
    Real-time filter of a RealizedElement.
    """
    def __init__(self, realized: RealizedElement) -> None:
        ...
    def free_response(self) -> float:
        ...
    def reset(self) -> None:
        ...
    def run(self, x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    def update(self, x: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    @property
    def feedthrough(self) -> float:
        ...
class DecouplerStructure:
    """
    Series (u = D r) or inverted (figure 4.4).
    
    Members:
    
      series
    
      inverted
    """
    __members__: typing.ClassVar[dict[str, DecouplerStructure]]
    inverted: typing.ClassVar[DecouplerStructure]
    series: typing.ClassVar[DecouplerStructure]
    @typing.overload
    def __eq__(self, other: DecouplerStructure) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: DecouplerStructure) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class DecouplerFilterStatus:
    """
    Run-time record of a DecouplerFilter.
    """
    @property
    def message(self) -> str:
        ...
    @property
    def samples(self) -> int:
        ...
    @property
    def saturated_samples(self) -> int:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def unresolved_samples(self) -> int:
        ...
class DecouplerFilter:
    """
    Real-time MIMO decoupler (private; use fracpp.DecouplerFilter).
    """
    @staticmethod
    def from_design(design: Decoupler, dt: typing.SupportsFloat | typing.SupportsIndex, omega_b: typing.SupportsFloat | typing.SupportsIndex = 0.001, omega_h: typing.SupportsFloat | typing.SupportsIndex | None = None, order: typing.SupportsInt | typing.SupportsIndex = 5, method: FractionalApprox = FractionalApprox.oustaloup, delay_order: typing.SupportsInt | typing.SupportsIndex = 3, points: typing.SupportsInt | typing.SupportsIndex = 200, lower: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None, upper: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None) -> DecouplerFilter:
        """
        The block of a designed decoupler (mimo::DecouplerFilter::from_design).
        """
    def __init__(self, structure: DecouplerStructure, direct: collections.abc.Sequence[Fotf], feedback: collections.abc.Sequence[Fotf], dt: typing.SupportsFloat | typing.SupportsIndex, omega_b: typing.SupportsFloat | typing.SupportsIndex = 0.001, omega_h: typing.SupportsFloat | typing.SupportsIndex | None = None, order: typing.SupportsInt | typing.SupportsIndex = 5, method: FractionalApprox = FractionalApprox.oustaloup, delay_order: typing.SupportsInt | typing.SupportsIndex = 3, points: typing.SupportsInt | typing.SupportsIndex = 200, lower: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None, upper: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None) -> None:
        ...
    def direct_element(self, i: typing.SupportsInt | typing.SupportsIndex, j: typing.SupportsInt | typing.SupportsIndex) -> RealizedElement:
        ...
    def exact_response(self, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> numpy.typing.NDArray[numpy.complex128]:
        ...
    def feedback_element(self, i: typing.SupportsInt | typing.SupportsIndex, j: typing.SupportsInt | typing.SupportsIndex) -> RealizedElement:
        ...
    def frequency_response(self, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> numpy.typing.NDArray[numpy.complex128]:
        ...
    def reset(self) -> None:
        ...
    def run(self, references: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    def status(self) -> DecouplerFilterStatus:
        ...
    def update(self, r: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def element_errors(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def feedback_errors(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def max_relative_error(self) -> float:
        ...
    @property
    def omega(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def relative_error(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def size(self) -> int:
        ...
    @property
    def structure(self) -> DecouplerStructure:
        ...
class FoPidForm:
    """
    Form of an FO-PID controller.
    
    Members:
    
      parallel
    
      pi_power
    
      pd_power
    """
    __members__: typing.ClassVar[dict[str, FoPidForm]]
    parallel: typing.ClassVar[FoPidForm]
    pd_power: typing.ClassVar[FoPidForm]
    pi_power: typing.ClassVar[FoPidForm]
    @typing.overload
    def __eq__(self, other: FoPidForm) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: FoPidForm) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class FoPid:
    """
    FO-PID family controller (private; use fracpp.control.fopid).
    """
    def __getstate__(self) -> tuple[float, float, float, float, float, float, FoPidForm]:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def evaluate(self, s: typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    def frequency_response(self, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]]:
        ...
    def is_fotf(self) -> bool:
        ...
    def is_proper(self) -> bool:
        ...
    def to_fotf(self) -> Fotf:
        ...
    @property
    def form(self) -> FoPidForm:
        ...
    @property
    def kd(self) -> float:
        ...
    @property
    def ki(self) -> float:
        ...
    @property
    def kp(self) -> float:
        ...
    @property
    def lam(self) -> float:
        ...
    @property
    def mu(self) -> float:
        ...
    @property
    def tf(self) -> float:
        ...
class BlockRealization:
    """
    Realization of a FoPidBlock's fractional operators.
    
    Members:
    
      kernel
    
      oustaloup
    
      cfe
    """
    __members__: typing.ClassVar[dict[str, BlockRealization]]
    cfe: typing.ClassVar[BlockRealization]
    kernel: typing.ClassVar[BlockRealization]
    oustaloup: typing.ClassVar[BlockRealization]
    @typing.overload
    def __eq__(self, other: BlockRealization) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: BlockRealization) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class AntiWindup:
    """
    Anti-windup scheme of a FoPidBlock.
    
    Members:
    
      none
    
      back_calculation
    
      conditional
    """
    __members__: typing.ClassVar[dict[str, AntiWindup]]
    back_calculation: typing.ClassVar[AntiWindup]
    conditional: typing.ClassVar[AntiWindup]
    none: typing.ClassVar[AntiWindup]
    @typing.overload
    def __eq__(self, other: AntiWindup) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: AntiWindup) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class FoPidBlockOptions:
    """
    Options of a FoPidBlock (private).
    """
    def __init__(self, dt: typing.SupportsFloat | typing.SupportsIndex, realization: str = 'kernel', omega_b: typing.SupportsFloat | typing.SupportsIndex = 0.001, omega_h: typing.SupportsFloat | typing.SupportsIndex = 0.0, order: typing.SupportsInt | typing.SupportsIndex = 5, tol: typing.SupportsFloat | typing.SupportsIndex = 1e-08, window: typing.SupportsInt | typing.SupportsIndex = 8, horizon_steps: typing.SupportsFloat | typing.SupportsIndex = 100000000.0, u_min: typing.SupportsFloat | typing.SupportsIndex = ..., u_max: typing.SupportsFloat | typing.SupportsIndex = ..., rate_limit: typing.SupportsFloat | typing.SupportsIndex = ..., antiwindup: str = 'none', tracking_gain: typing.SupportsFloat | typing.SupportsIndex = 0.0, b: typing.SupportsFloat | typing.SupportsIndex = 1.0, c: typing.SupportsFloat | typing.SupportsIndex = 1.0, transfer_time: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    @property
    def antiwindup(self) -> AntiWindup:
        ...
    @property
    def b(self) -> float:
        ...
    @property
    def c(self) -> float:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def horizon_steps(self) -> float:
        ...
    @property
    def omega_b(self) -> float:
        ...
    @property
    def omega_h(self) -> float:
        ...
    @property
    def order(self) -> int:
        ...
    @property
    def rate_limit(self) -> float:
        ...
    @property
    def realization(self) -> BlockRealization:
        ...
    @property
    def tol(self) -> float:
        ...
    @property
    def tracking_gain(self) -> float:
        ...
    @property
    def transfer_time(self) -> float:
        ...
    @property
    def u_max(self) -> float:
        ...
    @property
    def u_min(self) -> float:
        ...
    @property
    def window(self) -> int:
        ...
class FoPidBlockStatus:
    """
    Run-time conditions of a FoPidBlock.
    """
    def __repr__(self) -> str:
        ...
    @property
    def integrator_held(self) -> bool:
        ...
    @property
    def manual(self) -> bool:
        ...
    @property
    def rate_limited(self) -> bool:
        ...
    @property
    def rate_limited_steps(self) -> int:
        ...
    @property
    def saturated(self) -> bool:
        ...
    @property
    def saturated_steps(self) -> int:
        ...
    @property
    def steps(self) -> int:
        ...
class RealizationReport:
    """
    Frequency-response error of a FoPidBlock's realization.
    """
    @property
    def exact(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    @property
    def kernel_error(self) -> float:
        ...
    @property
    def max_relative_error(self) -> float:
        ...
    @property
    def memory_bytes(self) -> int:
        ...
    @property
    def n_modes(self) -> int:
        ...
    @property
    def omega(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def realization(self) -> BlockRealization:
        ...
    @property
    def relative_error(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def response(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
class FoPidBlock:
    """
    Real-time FO-PID block (private; use fracpp.control.FoPidBlock).
    """
    def __init__(self, controller: FoPid, options: FoPidBlockOptions) -> None:
        ...
    def frequency_response(self, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    def preview(self, reference: typing.SupportsFloat | typing.SupportsIndex, measurement: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def realization_error(self, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> RealizationReport:
        ...
    def reset(self) -> None:
        ...
    def run(self, reference: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], measurement: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    def set_auto(self) -> None:
        ...
    def set_manual(self, u: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def update(self, reference: typing.SupportsFloat | typing.SupportsIndex, measurement: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    @property
    def controller(self) -> FoPid:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def memory_bytes(self) -> int:
        ...
    @property
    def n_modes(self) -> int:
        ...
    @property
    def options(self) -> FoPidBlockOptions:
        ...
    @property
    def output(self) -> float:
        ...
    @property
    def status(self) -> FoPidBlockStatus:
        ...
    @property
    def tracking_gain(self) -> float:
        ...
class LoopSimulation:
    """
    Samples of a simulated FO-PID loop (private).
    """
    @property
    def delay_samples(self) -> int:
        ...
    @property
    def disturbance(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def e(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def fractional_delay(self) -> float:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def reference(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def status(self) -> FoPidBlockStatus:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def u(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def y(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class LoopTransfer:
    """
    A closed-loop transfer function of unity negative feedback.
    
    Members:
    
      L
    
      S
    
      T
    
      CS
    
      GS
    """
    CS: typing.ClassVar[LoopTransfer]
    GS: typing.ClassVar[LoopTransfer]
    L: typing.ClassVar[LoopTransfer]
    S: typing.ClassVar[LoopTransfer]
    T: typing.ClassVar[LoopTransfer]
    __members__: typing.ClassVar[dict[str, LoopTransfer]]
    @typing.overload
    def __eq__(self, other: LoopTransfer) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: LoopTransfer) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class LoopSignal:
    """
    Which step a closed-loop response is to.
    
    Members:
    
      reference
    
      disturbance
    """
    __members__: typing.ClassVar[dict[str, LoopSignal]]
    disturbance: typing.ClassVar[LoopSignal]
    reference: typing.ClassVar[LoopSignal]
    @typing.overload
    def __eq__(self, other: LoopSignal) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: LoopSignal) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class PeakGain:
    """
    A peak of |S(jw)| or |T(jw)|.
    """
    @property
    def omega(self) -> float:
        ...
    @property
    def value(self) -> float:
        ...
class LoopStability:
    """
    Nyquist count of the closed-loop poles in Re s > 0.
    """
    @property
    def closed_loop_rhp_poles(self) -> int:
        ...
    @property
    def encirclements(self) -> int:
        ...
    @property
    def error(self) -> float:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def min_return_difference(self) -> float:
        ...
    @property
    def omega_max(self) -> float:
        ...
    @property
    def omega_min(self) -> float:
        ...
    @property
    def open_loop_rhp_poles(self) -> int:
        ...
    @property
    def stable(self) -> bool:
        ...
    @property
    def success(self) -> bool:
        ...
class LoopResponse:
    """
    A closed-loop step response (y and u).
    """
    @property
    def control(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def control_error(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def output(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def output_error(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def signal(self) -> LoopSignal:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def time(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class StepMetrics:
    """
    Step-response characteristics with error integrals.
    """
    @property
    def iae(self) -> float:
        ...
    @property
    def ise(self) -> float:
        ...
    @property
    def itae(self) -> float:
        ...
    @property
    def itse(self) -> float:
        ...
    @property
    def overshoot(self) -> float:
        ...
    @property
    def peak(self) -> float:
        ...
    @property
    def peak_control(self) -> float:
        ...
    @property
    def peak_time(self) -> float:
        ...
    @property
    def rise_time(self) -> float:
        ...
    @property
    def settling_max(self) -> float:
        ...
    @property
    def settling_min(self) -> float:
        ...
    @property
    def settling_time(self) -> float:
        ...
    @property
    def steady_state_value(self) -> float:
        ...
    @property
    def undershoot(self) -> float:
        ...
class FeedbackLoop:
    """
    Unity negative feedback loop (private; use fracpp.control.feedback_loop).
    """
    def __init__(self, plant: typing.Any, controller: typing.Any) -> None:
        ...
    def dc_gain(self, which: LoopTransfer) -> float:
        ...
    def evaluate(self, which: LoopTransfer, s: typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    def frequency_response(self, which: LoopTransfer, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]]:
        ...
    def margins(self, omega_min: typing.SupportsFloat | typing.SupportsIndex = 0.0001, omega_max: typing.SupportsFloat | typing.SupportsIndex = 10000.0, points_per_decade: typing.SupportsInt | typing.SupportsIndex = 200) -> StabilityMargins:
        ...
    def peak_complementary(self, omega_min: typing.SupportsFloat | typing.SupportsIndex = 0.0001, omega_max: typing.SupportsFloat | typing.SupportsIndex = 10000.0, points_per_decade: typing.SupportsInt | typing.SupportsIndex = 100) -> PeakGain:
        ...
    def peak_sensitivity(self, omega_min: typing.SupportsFloat | typing.SupportsIndex = 0.0001, omega_max: typing.SupportsFloat | typing.SupportsIndex = 10000.0, points_per_decade: typing.SupportsInt | typing.SupportsIndex = 100) -> PeakGain:
        ...
    def stability(self) -> LoopStability:
        ...
    def step_response(self, t: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], signal: LoopSignal = LoopSignal.reference, nodes: typing.SupportsInt | typing.SupportsIndex = 0, tol: typing.SupportsFloat | typing.SupportsIndex = 1e-06) -> LoopResponse:
        ...
    @property
    def delay(self) -> float:
        ...
    @property
    def relative_order(self) -> float:
        ...
class MimoLoopResponse:
    """
    Step-response matrix of a decentralized loop.
    """
    @property
    def input_error(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def inputs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def output_error(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def outputs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def signal(self) -> LoopSignal:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def time(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class MimoFeedbackLoop:
    """
    Decentralized loop L = P D K (private; use fracpp.control.feedback_loop).
    """
    def __init__(self, plant: TfMatrix, controllers: collections.abc.Sequence, decoupler: TfMatrix | None = None) -> None:
        ...
    def evaluate(self, which: LoopTransfer, s: complex | typing.SupportsComplex | typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, n]"]:
        ...
    def evaluate_points(self, which: LoopTransfer, s: typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]) -> numpy.typing.NDArray[numpy.complex128]:
        """
        The matrix at every point of s, shape (len(s), n, n).
        """
    def stability(self) -> LoopStability:
        ...
    def step_response(self, t: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], signal: LoopSignal = LoopSignal.reference, nodes: typing.SupportsInt | typing.SupportsIndex = 0, tol: typing.SupportsFloat | typing.SupportsIndex = 1e-06) -> MimoLoopResponse:
        ...
    @property
    def size(self) -> int:
        ...
class FrequencySpecs:
    """
    Frequency-domain specifications (private; use fracpp.control.FrequencySpecs).
    """
    def __init__(self, omega_c: typing.SupportsFloat | typing.SupportsIndex, phase_margin: typing.SupportsFloat | typing.SupportsIndex, flat_phase: bool = True, omega_t: typing.SupportsFloat | typing.SupportsIndex = ..., t_max_db: typing.SupportsFloat | typing.SupportsIndex = -20.0, omega_s: typing.SupportsFloat | typing.SupportsIndex = ..., s_max_db: typing.SupportsFloat | typing.SupportsIndex = -20.0) -> None:
        ...
    @property
    def flat_phase(self) -> bool:
        ...
    @property
    def omega_c(self) -> float:
        ...
    @property
    def omega_s(self) -> float:
        ...
    @property
    def omega_t(self) -> float:
        ...
    @property
    def phase_margin(self) -> float:
        ...
    @property
    def s_max_db(self) -> float:
        ...
    @property
    def t_max_db(self) -> float:
        ...
class SpecCheck:
    """
    One specification of a tuning result.
    """
    def __repr__(self) -> str:
        ...
    @property
    def achieved(self) -> float:
        ...
    @property
    def error(self) -> float:
        ...
    @property
    def holds(self) -> bool:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def target(self) -> float:
        ...
    @property
    def unit(self) -> str:
        ...
class TuningResult:
    """
    Result of a tuning (private; fracpp.control.TuningResult wraps it).
    """
    @property
    def candidates(self) -> int:
        ...
    @property
    def closed_loop_rhp_poles(self) -> float:
        ...
    @property
    def closed_loop_stable(self) -> bool:
        ...
    @property
    def controller(self) -> FoPid:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def ms(self) -> float:
        ...
    @property
    def nfev(self) -> int:
        ...
    @property
    def specs(self) -> list[SpecCheck]:
        ...
    @property
    def stability_assessed(self) -> bool:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def targets(self) -> FrequencySpecs:
        ...
class InvariantPhaseMarginDesign:
    """
    Result of invariant_phase_margin_design (private).
    """
    @property
    def alpha(self) -> float:
        ...
    @property
    def controller(self) -> Fotf:
        ...
    @property
    def factor(self) -> FoPid:
        ...
    @property
    def h(self) -> float:
        ...
    @property
    def l(self) -> float:
        ...
    @property
    def loop(self) -> Fotf:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def predicted_phase_margin(self) -> float:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def tuning(self) -> TuningResult:
        ...
class Fopdt:
    """
    K exp(-L s) / (T s^alpha + 1) (private; use fracpp.control.fopdt).
    """
    def __getstate__(self) -> tuple[float, float, float, float]:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def relative_delay(self) -> float:
        ...
    def time_scale(self) -> float:
        ...
    def to_fotf(self) -> Fotf:
        ...
    @property
    def alpha(self) -> float:
        ...
    @property
    def delay(self) -> float:
        ...
    @property
    def gain(self) -> float:
        ...
    @property
    def time_constant(self) -> float:
        ...
class IntegerFopdt:
    """
    Integer FOPDT matching an FO one at DC and its phase crossover.
    """
    @property
    def model(self) -> Fopdt:
        ...
    @property
    def phase_crossover(self) -> float:
        ...
class RuleTuning:
    """
    A controller from a tuning rule and the rule's validity.
    """
    @property
    def controller(self) -> FoPid:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def model(self) -> Fopdt:
        ...
    @property
    def relative_delay(self) -> float:
        ...
    @property
    def rule(self) -> str:
        ...
    @property
    def valid(self) -> bool:
        ...
class CostResponse:
    """
    A closed-loop step response on the cost grid.
    """
    @property
    def control(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def control_error_estimate(self) -> float:
        ...
    @property
    def error(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def error_estimate(self) -> float:
        ...
    @property
    def output(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class LoopCost:
    """
    Costs, Ms and responses of one loop.
    """
    @property
    def cost(self) -> float:
        ...
    @property
    def error_estimate(self) -> float:
        ...
    @property
    def load(self) -> CostResponse:
        ...
    @property
    def load_cost(self) -> float:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def ms(self) -> float:
        ...
    @property
    def ms_omega(self) -> float:
        ...
    @property
    def peak_effort(self) -> float:
        ...
    @property
    def setpoint(self) -> CostResponse:
        ...
    @property
    def setpoint_cost(self) -> float:
        ...
    @property
    def stability(self) -> LoopStability:
        ...
    @property
    def success(self) -> bool:
        ...
class OptimalTuning:
    """
    Result of optimize_fopid.
    """
    @property
    def controller(self) -> FoPid:
        ...
    @property
    def cost(self) -> float:
        ...
    @property
    def evaluations(self) -> int:
        ...
    @property
    def initial(self) -> FoPid:
        ...
    @property
    def initial_cost(self) -> float:
        ...
    @property
    def initial_rule(self) -> str:
        ...
    @property
    def load_cost(self) -> float:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def ms(self) -> float:
        ...
    @property
    def peak_effort(self) -> float:
        ...
    @property
    def seconds(self) -> float:
        ...
    @property
    def setpoint_cost(self) -> float:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def t_final(self) -> float:
        ...
class DecentralizedDesign:
    """
    Result of tune_decentralized (private; fracpp.control.DecentralizedDesign wraps it).
    """
    @property
    def controllers(self) -> list[FoPid]:
        ...
    @property
    def decoupler(self) -> TfMatrix | None:
        ...
    @property
    def diagonal(self) -> list[Fotf | FotfSum]:
        ...
    @property
    def interaction_residue(self) -> float:
        ...
    @property
    def loop(self) -> MimoFeedbackLoop | None:
        ...
    @property
    def loops(self) -> list[TuningResult]:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def pairs(self) -> list[tuple[int, int]]:
        ...
    @property
    def residue_omega(self) -> float:
        ...
    @property
    def stability(self) -> LoopStability:
        ...
    @property
    def success(self) -> bool:
        ...
class MpcModel:
    """
    Discrete prediction model of the MPC (private; use fracpp.control.MpcModel).
    """
    def __init__(self, A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], B: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], C: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], D: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], Ts: typing.SupportsFloat | typing.SupportsIndex, input_map: str = 'linear', description: str = '') -> None:
        ...
    def simulate(self, u: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], x0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Outputs (n_outputs x N) for inputs u (n_inputs x N).
        """
    @property
    def A(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def B(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def C(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def D(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def Ts(self) -> float:
        ...
    @property
    def description(self) -> str:
        ...
    @property
    def input_map(self) -> str:
        ...
    @property
    def n_inputs(self) -> int:
        ...
    @property
    def n_outputs(self) -> int:
        ...
    @property
    def n_states(self) -> int:
        ...
class MpcSolveStatus:
    """
    Outcome of an Mpc step's solve.
    
    Members:
    
      converged
    
      iteration_limit
    
      time_budget
    
      roundoff_limited
    
      fallback
    
      not_solved
    """
    __members__: typing.ClassVar[dict[str, MpcSolveStatus]]
    converged: typing.ClassVar[MpcSolveStatus]
    fallback: typing.ClassVar[MpcSolveStatus]
    iteration_limit: typing.ClassVar[MpcSolveStatus]
    not_solved: typing.ClassVar[MpcSolveStatus]
    roundoff_limited: typing.ClassVar[MpcSolveStatus]
    time_budget: typing.ClassVar[MpcSolveStatus]
    @typing.overload
    def __eq__(self, other: MpcSolveStatus) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: MpcSolveStatus) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class DenseQpStatus:
    """
    Outcome of a dense QP solve (Goldfarb-Idnani).
    
    Members:
    
      optimal
    
      infeasible
    
      iteration_limit
    
      time_limit
    
      not_solved
    """
    __members__: typing.ClassVar[dict[str, DenseQpStatus]]
    infeasible: typing.ClassVar[DenseQpStatus]
    iteration_limit: typing.ClassVar[DenseQpStatus]
    not_solved: typing.ClassVar[DenseQpStatus]
    optimal: typing.ClassVar[DenseQpStatus]
    time_limit: typing.ClassVar[DenseQpStatus]
    @typing.overload
    def __eq__(self, other: DenseQpStatus) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: DenseQpStatus) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class DenseQpResult:
    """
    Result of dense_qp_solve.
    """
    @property
    def active(self) -> list[int]:
        ...
    @property
    def bound_multipliers(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def iterations(self) -> int:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def multipliers(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def objective(self) -> float:
        ...
    @property
    def status(self) -> DenseQpStatus:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def x(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class MpcStatus:
    """
    Status of the last Mpc step.
    """
    def __repr__(self) -> str:
        ...
    @property
    def active_set(self) -> bool:
        ...
    @property
    def constraint_violation(self) -> float:
        ...
    @property
    def cost(self) -> float:
        ...
    @property
    def iterations(self) -> int:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def nlopt_result(self) -> int:
        ...
    @property
    def output_violation(self) -> float:
        ...
    @property
    def solve_time(self) -> float:
        ...
    @property
    def status(self) -> MpcSolveStatus:
        ...
    @property
    def success(self) -> bool:
        ...
class Mpc:
    """
    Model predictive controller (private; use fracpp.control.Mpc).
    """
    def __init__(self, A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], B: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], C: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], D: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], Ts: typing.SupportsFloat | typing.SupportsIndex, input_map: str = 'linear', Np: typing.SupportsInt | typing.SupportsIndex = 10, Nu: typing.SupportsInt | typing.SupportsIndex = 2, wy: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ..., wu: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ..., wdu: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ..., u_target: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ..., u_min: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ..., u_max: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ..., du_min: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ..., du_max: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ..., y_min: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ..., y_max: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ..., slack_weight: typing.SupportsFloat | typing.SupportsIndex = 10000.0, disturbance: str = 'constant_output', bound_solver: str = 'lbfgs', time_budget: typing.SupportsFloat | typing.SupportsIndex = ..., max_iterations: typing.SupportsInt | typing.SupportsIndex = 2000, tolerance: typing.SupportsFloat | typing.SupportsIndex = 1e-12, solver: str = 'auto', slack_linear_weight: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def planned_inputs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    def predicted_outputs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    def reset(self, x0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ..., u0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ...) -> None:
        ...
    def run_plant(self, A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], B: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], C: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], D: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], input_map: str, x0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], reference: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], disturbance: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"]) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]]:
        ...
    def step(self, y_measured: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], reference: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def disturbance(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def last_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def n_inputs(self) -> int:
        ...
    @property
    def n_outputs(self) -> int:
        ...
    @property
    def n_variables(self) -> int:
        ...
    @property
    def state(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def status(self) -> MpcStatus:
        ...
class HeldFractionalIntegral:
    """
    Riemann-Liouville integral I^alpha of a signal held backward between samples, bounded memory (exact for a sign pattern switching at samples: the closed forms of dissertation eq. 4.44).
    """
    def __init__(self, dt: typing.SupportsFloat | typing.SupportsIndex, alpha: typing.SupportsFloat | typing.SupportsIndex, tol: typing.SupportsFloat | typing.SupportsIndex = 1e-10, window: typing.SupportsInt | typing.SupportsIndex = 16, horizon_steps: typing.SupportsFloat | typing.SupportsIndex = 1000000000.0) -> None:
        ...
    def reset(self) -> None:
        ...
    def update(self, x: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    @property
    def kernel_error(self) -> float:
        ...
    @property
    def n_modes(self) -> int:
        ...
    @property
    def steps(self) -> int:
        ...
class SlidingModeEsc:
    """
    Fractional-order sliding-mode extremum seeking (maximum), dissertation eqs. 4.40-4.43 with rho of Theorem 9; q = 1 is the integer-order SM-ESC. update(y) takes y(t_n) and returns the next process input.
    """
    def __init__(self, dt: typing.SupportsFloat | typing.SupportsIndex, q: typing.SupportsFloat | typing.SupportsIndex = 0.5, gamma0: typing.SupportsFloat | typing.SupportsIndex = 1.0, gamma1: typing.SupportsFloat | typing.SupportsIndex = 1.0, gamma2: typing.SupportsFloat | typing.SupportsIndex = 1.0, k_r1: typing.SupportsFloat | typing.SupportsIndex = 0.0, k_r2: typing.SupportsFloat | typing.SupportsIndex = 0.0, y_r0: typing.SupportsFloat | typing.SupportsIndex = 0.0, y_r_max: typing.SupportsFloat | typing.SupportsIndex = ..., h_bar: typing.SupportsFloat | typing.SupportsIndex = 0.0, f_tilde: typing.SupportsFloat | typing.SupportsIndex = 0.0, varpi: typing.SupportsFloat | typing.SupportsIndex = 0.0, k_min: typing.SupportsFloat | typing.SupportsIndex = 1.0, alpha: typing.SupportsFloat | typing.SupportsIndex = 1.0, alpha1: typing.SupportsFloat | typing.SupportsIndex = 1.0, u0: typing.SupportsFloat | typing.SupportsIndex = 0.0, u_min: typing.SupportsFloat | typing.SupportsIndex = ..., u_max: typing.SupportsFloat | typing.SupportsIndex = ..., tol: typing.SupportsFloat | typing.SupportsIndex = 1e-10, window: typing.SupportsInt | typing.SupportsIndex = 16, horizon_steps: typing.SupportsFloat | typing.SupportsIndex = 1000000000.0) -> None:
        ...
    def reset(self) -> None:
        ...
    def run(self, measurement: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    def update(self, y: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def error(self) -> float:
        ...
    @property
    def fractional_term(self) -> float:
        ...
    @property
    def n_modes(self) -> int:
        ...
    @property
    def output(self) -> float:
        ...
    @property
    def q(self) -> float:
        ...
    @property
    def reference(self) -> float:
        ...
    @property
    def rho(self) -> float:
        ...
    @property
    def steps(self) -> int:
        ...
    @property
    def tau(self) -> float:
        ...
    @property
    def time(self) -> float:
        ...
    @property
    def velocity(self) -> float:
        ...
class SinusoidalEsc:
    """
    Classic sinusoidal (perturbation) extremum seeking: dither a sin(omega t), high-pass washout omega_h, demodulation, low-pass omega_l, integrator gain k (> 0: maximum).
    """
    def __init__(self, dt: typing.SupportsFloat | typing.SupportsIndex, a: typing.SupportsFloat | typing.SupportsIndex = 1.0, omega: typing.SupportsFloat | typing.SupportsIndex = 1.0, omega_h: typing.SupportsFloat | typing.SupportsIndex = 0.1, omega_l: typing.SupportsFloat | typing.SupportsIndex = 1.0, k: typing.SupportsFloat | typing.SupportsIndex = 1.0, phase: typing.SupportsFloat | typing.SupportsIndex = 0.0, u0: typing.SupportsFloat | typing.SupportsIndex = 0.0, u_min: typing.SupportsFloat | typing.SupportsIndex = ..., u_max: typing.SupportsFloat | typing.SupportsIndex = ...) -> None:
        ...
    def reset(self) -> None:
        ...
    def run(self, measurement: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    def update(self, y: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def estimate(self) -> float:
        ...
    @property
    def gradient(self) -> float:
        ...
    @property
    def output(self) -> float:
        ...
    @property
    def steps(self) -> int:
        ...
class EscResponse:
    """
    Samples of an ESC run: time, inputs u, outputs y; unpacks as t, u, y.
    """
    def __iter__(self) -> collections.abc.Iterator:
        ...
    @property
    def inputs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def outputs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def time(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class PlasmaCaseOptions:
    """
    The plasma impedance-matching case of dissertation sec. 5.7 (capacitances in pF).
    """
    def __init__(self, dt: typing.SupportsFloat | typing.SupportsIndex = 0.01, c_initial: typing.SupportsFloat | typing.SupportsIndex = 400.0, c_min: typing.SupportsFloat | typing.SupportsIndex = 100.0, c_max: typing.SupportsFloat | typing.SupportsIndex = 2000.0, seed: typing.SupportsInt | typing.SupportsIndex = 0, actuator_num: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ..., actuator_den: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ..., actuator_dt: typing.SupportsFloat | typing.SupportsIndex = 0.1, temperature_amplitude: typing.SupportsFloat | typing.SupportsIndex = 10.0, temperature_period: typing.SupportsFloat | typing.SupportsIndex = 20.0, pressure_step: typing.SupportsFloat | typing.SupportsIndex = 30.0, pressure_step_time: typing.SupportsFloat | typing.SupportsIndex = 15.0, gas_flow_noise: typing.SupportsFloat | typing.SupportsIndex = 0.5, noise_interval: typing.SupportsFloat | typing.SupportsIndex = 0.1, frequency: typing.SupportsFloat | typing.SupportsIndex = 13560000.0, source_resistance: typing.SupportsFloat | typing.SupportsIndex = 50.0, forward_power: typing.SupportsFloat | typing.SupportsIndex = 1000.0, inductance: typing.SupportsFloat | typing.SupportsIndex = 5.28e-07, nominal_impedance: complex | typing.SupportsComplex | typing.SupportsFloat | typing.SupportsIndex = (5-30j), vacuum_capacitance: typing.SupportsFloat | typing.SupportsIndex = 5e-10, temperature: typing.SupportsFloat | typing.SupportsIndex = 110.0, pressure: typing.SupportsFloat | typing.SupportsIndex = 300.0, gas_flow: typing.SupportsFloat | typing.SupportsIndex = 45.0, temperature_exponent: typing.SupportsFloat | typing.SupportsIndex = 2.0, flow_exponent: typing.SupportsFloat | typing.SupportsIndex = 1.0, pressure_exponent: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> None:
        ...
    def with_seed(self, seed: typing.SupportsInt | typing.SupportsIndex) -> PlasmaCaseOptions:
        ...
    @property
    def actuator_den(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def actuator_dt(self) -> float:
        ...
    @property
    def actuator_num(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def c_initial(self) -> float:
        ...
    @property
    def c_max(self) -> float:
        ...
    @property
    def c_min(self) -> float:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def forward_power(self) -> float:
        ...
    @property
    def frequency(self) -> float:
        ...
    @property
    def inductance(self) -> float:
        ...
    @property
    def nominal_impedance(self) -> complex:
        ...
    @property
    def seed(self) -> int:
        ...
    @property
    def source_resistance(self) -> float:
        ...
    @property
    def vacuum_capacitance(self) -> float:
        ...
class MatchingOptimum:
    """
    Capacitance (pF) of maximum load power and that power (W).
    """
    @property
    def capacitance(self) -> float:
        ...
    @property
    def power(self) -> float:
        ...
class PlasmaMatchingCase:
    """
    The plasma matching case as a process: step(C command, pF) -> load power (W).
    """
    def __init__(self, options: PlasmaCaseOptions) -> None:
        ...
    def reset(self) -> None:
        ...
    def step(self, command: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    @property
    def capacitance(self) -> float:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def gas_flow(self) -> float:
        ...
    @property
    def impedance(self) -> complex:
        ...
    @property
    def pressure(self) -> float:
        ...
    @property
    def temperature(self) -> float:
        ...
    @property
    def time(self) -> float:
        ...
class PlasmaEscResult:
    """
    Samples of a closed loop of the plasma case and an ESC.
    """
    @property
    def capacitance(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def command(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def gas_flow(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def load_power(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def optimum_capacitance(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def optimum_power(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def pressure(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def reflected_power(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def reflection(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def temperature(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def time(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class AffineFoSystem:
    """
    D^alpha x = f(x) + G(x) u, y = h(x) with Python maps (private; use fracpp.control.affine_fo_system).
    """
    def __init__(self, f: typing.Any, g: typing.Any, h: typing.Any, alpha: typing.SupportsFloat | typing.SupportsIndex, n_states: typing.SupportsInt | typing.SupportsIndex, n_inputs: typing.SupportsInt | typing.SupportsIndex, n_outputs: typing.SupportsInt | typing.SupportsIndex, f_jacobian: typing.Any = None, h_jacobian: typing.Any = None) -> None:
        ...
    @property
    def alpha(self) -> float:
        ...
    @property
    def n_inputs(self) -> int:
        ...
    @property
    def n_outputs(self) -> int:
        ...
    @property
    def n_states(self) -> int:
        ...
class JacobianLinearization:
    """
    Jacobian linearization (eqs. 3.88-3.89).
    """
    @property
    def A(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def B(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def C(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def residual(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def u0(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def x0(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def y0(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class LinearizingControl:
    """
    u = s(x) + sigma(x) v and z = T(x) (private; use fracpp.control.feedback_linearize).
    """
    def evaluate(self, x: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], v: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    def inverse_transform(self, z: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    def s(self, x: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    def sigma(self, x: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    def simulate(self, dt: typing.SupportsFloat | typing.SupportsIndex, reference: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], x0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], K: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], memory: str = 'bounded') -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]]:
        ...
    def transform(self, x: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def A(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def B(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def C(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def alpha(self) -> float:
        ...
    @property
    def kind(self) -> str:
        ...
    @property
    def linear_dimension(self) -> int:
        ...
    @property
    def max_residual(self) -> float:
        ...
    @property
    def min_rank_ratio(self) -> float:
        ...
    @property
    def relative_degree(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 1]"]:
        ...
    @property
    def transform_matrix(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def transform_offset(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def u0(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def x0(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def y_offset(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class StaticInverse:
    """
    Inverse of a monotone static map (private).
    """
    def __call__(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    def __init__(self, map: collections.abc.Callable[[float], typing.SupportsFloat | typing.SupportsIndex], u_min: typing.SupportsFloat | typing.SupportsIndex, u_max: typing.SupportsFloat | typing.SupportsIndex, grid: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def map(self, u: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    @property
    def increasing(self) -> bool:
        ...
    @property
    def u_max(self) -> float:
        ...
    @property
    def u_min(self) -> float:
        ...
    @property
    def w_max(self) -> float:
        ...
    @property
    def w_min(self) -> float:
        ...
class ChuckHeaterLinearization:
    """
    The chuck heater's linearizing control.
    """
    def input(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def control(self) -> LinearizingControl:
        ...
    @property
    def inverse(self) -> StaticInverse:
        ...
    @property
    def v_max(self) -> float:
        ...
    @property
    def v_min(self) -> float:
        ...
    @property
    def y0(self) -> float:
        ...
class CompensatedLoopRun:
    """
    A set-point run of a compensated FO-PI (private).
    """
    @property
    def input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def metrics(self) -> list[StepMetrics]:
        ...
    @property
    def output(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def pi_output(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def reference(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def segment_start(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 1]"]:
        ...
    @property
    def t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class IlcOptions:
    """
    Options of an Ilc (private; use fracpp.control.Ilc).
    """
    def __init__(self, p_gain: typing.SupportsFloat | typing.SupportsIndex = 0.0, d_gain: typing.SupportsFloat | typing.SupportsIndex = 0.0, alpha: typing.SupportsFloat | typing.SupportsIndex = 1.0, shift: typing.SupportsInt | typing.SupportsIndex = 0, forgetting: typing.SupportsFloat | typing.SupportsIndex = 0.0, q_filter: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ..., u_min: typing.SupportsFloat | typing.SupportsIndex = ..., u_max: typing.SupportsFloat | typing.SupportsIndex = ..., divergence_ratio: typing.SupportsFloat | typing.SupportsIndex = 1000.0) -> None:
        ...
    @property
    def alpha(self) -> float:
        ...
    @property
    def d_gain(self) -> float:
        ...
    @property
    def divergence_ratio(self) -> float:
        ...
    @property
    def forgetting(self) -> float:
        ...
    @property
    def p_gain(self) -> float:
        ...
    @property
    def q_filter(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def shift(self) -> int:
        ...
    @property
    def u_max(self) -> float:
        ...
    @property
    def u_min(self) -> float:
        ...
class IlcStatus:
    """
    Run-time state of an Ilc after its last update.
    """
    def __repr__(self) -> str:
        ...
    @property
    def diverged(self) -> bool:
        ...
    @property
    def error_max(self) -> float:
        ...
    @property
    def error_rms(self) -> float:
        ...
    @property
    def first_error_rms(self) -> float:
        ...
    @property
    def saturated(self) -> bool:
        ...
    @property
    def trials(self) -> int:
        ...
class Ilc:
    """
    Real-time ILC block (private; use fracpp.control.Ilc).
    """
    def __init__(self, n_samples: typing.SupportsInt | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex, options: IlcOptions) -> None:
        ...
    @typing.overload
    def reset(self) -> None:
        ...
    @typing.overload
    def reset(self, u0: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> None:
        ...
    def update(self, error: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def learning_weights(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def n_samples(self) -> int:
        ...
    @property
    def options(self) -> IlcOptions:
        ...
    @property
    def status(self) -> IlcStatus:
        ...
class IlcConvergence:
    """
    Contraction of an ILC predicted from a plant model.
    """
    def __repr__(self) -> str:
        ...
    @property
    def contraction(self) -> float:
        ...
    @property
    def converges(self) -> bool:
        ...
    @property
    def first_markov(self) -> float:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def monotone(self) -> bool:
        ...
    @property
    def scalar_factor(self) -> float:
        ...
    @property
    def text_applies(self) -> bool:
        ...
    @property
    def text_factor(self) -> float:
        ...
    @property
    def triangular(self) -> bool:
        ...
class IlcRun:
    """
    Per-trial record of an ILC run (private; use fracpp.control.run_ilc).
    """
    @property
    def error_max(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def error_rms(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def errors(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def inputs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def outputs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def reference(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def status(self) -> IlcStatus:
        ...
    @property
    def success(self) -> bool:
        ...
    @property
    def time(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def trials(self) -> int:
        ...
def _fode_grid(t0: typing.SupportsFloat | typing.SupportsIndex, t_end: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
def _linear_fode_exact(A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], B: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], C: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], D: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], alpha: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], u: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], x0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"]) -> LinearFodeResult:
    ...
def _solve_fode(fun: typing.Any, jac: typing.Any, args: tuple, t0: typing.SupportsFloat | typing.SupportsIndex, t_end: typing.SupportsFloat | typing.SupportsIndex, y0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], alpha: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], dt: typing.SupportsFloat | typing.SupportsIndex, method: str, corrector_iterations: typing.SupportsInt | typing.SupportsIndex, newton_max_iterations: typing.SupportsInt | typing.SupportsIndex, newton_tol: typing.SupportsFloat | typing.SupportsIndex) -> FodeResult:
    ...
def _solve_linear_fode(A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], B: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], C: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], D: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], alpha: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], t0: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex, n_times: typing.SupportsInt | typing.SupportsIndex, u: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], x0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], method: str) -> LinearFodeResult:
    ...
def _solve_multiterm(coeffs: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], orders: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], rhs: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], t0: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex, initial: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> MultitermResult:
    ...
def aic(sse: typing.SupportsFloat | typing.SupportsIndex, n: typing.SupportsInt | typing.SupportsIndex, k: typing.SupportsInt | typing.SupportsIndex) -> float:
    ...
def amigo(plant: Fopdt, pid: bool = False, filter_ratio: typing.SupportsFloat | typing.SupportsIndex = 10.0) -> RuleTuning:
    ...
def analyze_limit_cycle(dt: typing.SupportsFloat | typing.SupportsIndex, u: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], y: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], min_periods: typing.SupportsInt | typing.SupportsIndex, settle_periods: typing.SupportsInt | typing.SupportsIndex, rtol: typing.SupportsFloat | typing.SupportsIndex, n_harmonics: typing.SupportsInt | typing.SupportsIndex, max_periods: typing.SupportsInt | typing.SupportsIndex) -> LimitCycle:
    ...
def analyze_limit_cycle_at(t: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], u: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], y: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], min_periods: typing.SupportsInt | typing.SupportsIndex, settle_periods: typing.SupportsInt | typing.SupportsIndex, rtol: typing.SupportsFloat | typing.SupportsIndex, n_harmonics: typing.SupportsInt | typing.SupportsIndex, max_periods: typing.SupportsInt | typing.SupportsIndex) -> LimitCycle:
    ...
def approximation_error_continuous(system: Zpk, alpha: typing.SupportsFloat | typing.SupportsIndex, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> dict:
    ...
def approximation_error_discrete(system: DiscreteTf, alpha: typing.SupportsFloat | typing.SupportsIndex, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> dict:
    ...
def batch_markov_parameters(plant: Fotf, dt: typing.SupportsFloat | typing.SupportsIndex, n_samples: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
def carlson(alpha: typing.SupportsFloat | typing.SupportsIndex, iterations: typing.SupportsInt | typing.SupportsIndex, omega_c: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> Zpk:
    ...
def causal_convolution(w: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], y: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
def cfe(alpha: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex, rule: str, order: typing.SupportsInt | typing.SupportsIndex) -> DiscreteTf:
    ...
def chuck_heater_system() -> AffineFoSystem:
    ...
def cobs_decode(data: bytes) -> bytes:
    """
    Decode COBS (no delimiter). Raises ValueError unless data is exactly what cobs_encode produces.
    """
def cobs_encode(data: bytes) -> bytes:
    """
    COBS encoding of data (Cheshire & Baker 1999), without the 0x00 delimiter.
    """
def commensurate_realization(elements: collections.abc.Sequence[Fotf], noutputs: typing.SupportsInt | typing.SupportsIndex, ninputs: typing.SupportsInt | typing.SupportsIndex, max_denominator: typing.SupportsInt | typing.SupportsIndex = 1000, tolerance: typing.SupportsFloat | typing.SupportsIndex = 1e-09) -> CommensurateRealization:
    """
    Controllable canonical pseudo state space of row-major delay-free commensurate elements.
    """
def cost_time_grid(h: typing.SupportsFloat | typing.SupportsIndex, t_final: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
def crc16_ccitt_false(data: bytes) -> int:
    """
    CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection) of data.
    """
def criterion_value(criterion: str, residual: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], dt: typing.SupportsFloat | typing.SupportsIndex) -> float:
    ...
def decoupler(sys: TfMatrix, method: str = 'simplified', target: typing.Any = None) -> Decoupler:
    ...
def default_times(final_time: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    1001 points from 0 to final_time.
    """
def dense_qp_solve(H: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], f: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], b: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], lb: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ..., ub: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ..., max_iterations: typing.SupportsInt | typing.SupportsIndex = 1000) -> DenseQpResult:
    """
    min 1/2 x'Hx + f'x s.t. A x <= b, lb <= x <= ub by control::DenseQp (Goldfarb-Idnani 1983); A may be empty (0 rows), lb/ub empty = none.
    """
def encode_frame(type: typing.SupportsInt | typing.SupportsIndex, seq: typing.SupportsInt | typing.SupportsIndex, payload: bytes = b'', version: typing.SupportsInt | typing.SupportsIndex = 1) -> bytes:
    """
    One frame on the wire: COBS(version | type | seq | payload | CRC, CRC LSB first) + 0x00.
    """
def evaluate_loop_cost(plant: Fotf, controller: FoPid, criterion: str = 'iae', setpoint_weight: typing.SupportsFloat | typing.SupportsIndex = 1.0, load_weight: typing.SupportsFloat | typing.SupportsIndex = 0.0, t_final: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> LoopCost:
    ...
def evaluate_specs(controller: FoPid, plant: typing.Any, specs: FrequencySpecs) -> TuningResult:
    ...
def first_sheet_poles(den_coef: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], den_exp: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
    """
    Poles of 1 / sum a s^alpha on the first Riemann sheet.
    """
def first_sheet_roots(coefficients: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], exponents: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], max_denominator: typing.SupportsInt | typing.SupportsIndex = 1000, tolerance: typing.SupportsFloat | typing.SupportsIndex = 1e-09, max_degree: typing.SupportsInt | typing.SupportsIndex = 300, lambda_: typing.SupportsInt | typing.SupportsIndex = 0) -> FirstSheetRoots:
    ...
def fit_hammerstein(t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], u: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], y: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], u_nodes: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], alpha_grid: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], T_min: typing.SupportsFloat | typing.SupportsIndex, T_max: typing.SupportsFloat | typing.SupportsIndex, L_max: typing.SupportsFloat | typing.SupportsIndex, max_evaluations: typing.SupportsInt | typing.SupportsIndex) -> dict:
    ...
def fit_model(structure: str, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], y: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], u: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], method: str, criterion: str, optimizer: str, lower: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], upper: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], initial: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], order_grid: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], polish: bool, max_evaluations: typing.SupportsInt | typing.SupportsIndex, xtol_rel: typing.SupportsFloat | typing.SupportsIndex, pso: dict) -> dict:
    """
    Fits a model structure to time-domain data; returns a dict (see fracpp.identify.fit_model).
    """
def fmigo(plant: Fopdt) -> RuleTuning:
    ...
def fopdt(gain: typing.SupportsFloat | typing.SupportsIndex, time_constant: typing.SupportsFloat | typing.SupportsIndex, alpha: typing.SupportsFloat | typing.SupportsIndex, delay: typing.SupportsFloat | typing.SupportsIndex) -> Fopdt:
    ...
def fopdt_from_fotf(G: Fotf) -> Fopdt:
    ...
def fopdt_from_points(K: typing.SupportsFloat | typing.SupportsIndex, omega: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], g: collections.abc.Sequence[complex | typing.SupportsComplex | typing.SupportsFloat | typing.SupportsIndex], fixed_alpha: typing.SupportsFloat | typing.SupportsIndex) -> FopdtEstimate:
    ...
def fopdt_response(K: typing.SupportsFloat | typing.SupportsIndex, T: typing.SupportsFloat | typing.SupportsIndex, alpha: typing.SupportsFloat | typing.SupportsIndex, L: typing.SupportsFloat | typing.SupportsIndex, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
    ...
def fopid(kp: typing.SupportsFloat | typing.SupportsIndex, ki: typing.SupportsFloat | typing.SupportsIndex, lam: typing.SupportsFloat | typing.SupportsIndex, kd: typing.SupportsFloat | typing.SupportsIndex, mu: typing.SupportsFloat | typing.SupportsIndex, tf: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> FoPid:
    ...
@typing.overload
def forced_response(sys: typing.Any, t: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], u: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], method: str = 'auto', nodes: typing.SupportsInt | typing.SupportsIndex = 0, tol: typing.SupportsFloat | typing.SupportsIndex = 1e-08) -> TimeResponse:
    """
    Forced response of a Fotf or FotfSum to input samples u (one per time).
    """
@typing.overload
def forced_response(elements: collections.abc.Sequence, noutputs: typing.SupportsInt | typing.SupportsIndex, ninputs: typing.SupportsInt | typing.SupportsIndex, t: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], u: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"], method: str = 'auto', nodes: typing.SupportsInt | typing.SupportsIndex = 0, tol: typing.SupportsFloat | typing.SupportsIndex = 1e-08) -> TimeResponse:
    """
    Forced response of a matrix of row-major elements to u (ninputs x ntimes).
    """
def fotf_commensurate_order(sys: Fotf, max_denominator: typing.SupportsInt | typing.SupportsIndex = 1000, tolerance: typing.SupportsFloat | typing.SupportsIndex = 1e-09) -> CommensurateOrder:
    ...
def fotf_delayed_sum(a: Fotf, b: Fotf) -> FotfSum:
    ...
def fotf_feedback(sys1: Fotf, sys2: Fotf, sign: typing.SupportsInt | typing.SupportsIndex = -1) -> Fotf:
    ...
def fotf_frequency_response(sys: Fotf, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]]:
    ...
def fotf_pole_roots(sys: Fotf) -> FoRoots:
    ...
def fotf_root_locus(sys: Fotf, gains: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], max_step: typing.SupportsFloat | typing.SupportsIndex = 0.05) -> RootLocus:
    ...
def fotf_stability(sys: Fotf, method: str = 'auto') -> StabilityResult:
    ...
def fotf_stability_margins(sys: Fotf, omega_min: typing.SupportsFloat | typing.SupportsIndex = 0.0001, omega_max: typing.SupportsFloat | typing.SupportsIndex = 10000.0, points_per_decade: typing.SupportsInt | typing.SupportsIndex = 200) -> StabilityMargins:
    ...
def fotf_sum_frequency_response(sys: FotfSum, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]]:
    ...
def fotf_zero_roots(sys: Fotf) -> FoRoots:
    ...
def frac_derivative(y: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], alpha: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex, kind: str = 'caputo', method: str = 'lubich2', initial: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] = ..., memory: typing.SupportsFloat | typing.SupportsIndex = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
def frac_integral(y: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], alpha: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex, method: str = 'lubich2', memory: typing.SupportsFloat | typing.SupportsIndex = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
def fractional_kernel_soe(alpha: typing.SupportsFloat | typing.SupportsIndex, t_min: typing.SupportsFloat | typing.SupportsIndex, t_max: typing.SupportsFloat | typing.SupportsIndex, tol: typing.SupportsFloat | typing.SupportsIndex) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], int, float]:
    """
    Sum-of-exponentials kernel compression: (exponents, weights, power, measured_error).
    """
def gain_compensation(gains: NonlinearGains, kind: str, v: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
def gain_input(kind: str, u_low: typing.SupportsFloat | typing.SupportsIndex, u_high: typing.SupportsFloat | typing.SupportsIndex, n_steps: typing.SupportsInt | typing.SupportsIndex, hold: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
def gl_fir(alpha: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex, length: typing.SupportsInt | typing.SupportsIndex) -> DiscreteTf:
    ...
def grunwald_letnikov_weights(order: typing.SupportsFloat | typing.SupportsIndex, n: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
def hammerstein_inverse(u_nodes: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], y_nodes: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> StaticInverse:
    ...
def hammerstein_simulate(u_nodes: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], y_nodes: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], T: typing.SupportsFloat | typing.SupportsIndex, alpha: typing.SupportsFloat | typing.SupportsIndex, L: typing.SupportsFloat | typing.SupportsIndex, u: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], dt: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
@typing.overload
def ilc_convergence(plant: Fotf, n_samples: typing.SupportsInt | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex, options: IlcOptions) -> IlcConvergence:
    ...
@typing.overload
def ilc_convergence(markov: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], dt: typing.SupportsFloat | typing.SupportsIndex, options: IlcOptions) -> IlcConvergence:
    ...
def ilc_iteration_matrix(markov: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], dt: typing.SupportsFloat | typing.SupportsIndex, options: IlcOptions) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
@typing.overload
def impulse_response(sys: typing.Any, t: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], method: str = 'auto', nodes: typing.SupportsInt | typing.SupportsIndex = 0, tol: typing.SupportsFloat | typing.SupportsIndex = 1e-08) -> TimeResponse:
    """
    Impulse response of a Fotf or FotfSum.
    """
@typing.overload
def impulse_response(elements: collections.abc.Sequence, noutputs: typing.SupportsInt | typing.SupportsIndex, ninputs: typing.SupportsInt | typing.SupportsIndex, t: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], method: str = 'auto', nodes: typing.SupportsInt | typing.SupportsIndex = 0, tol: typing.SupportsFloat | typing.SupportsIndex = 1e-08) -> TimeResponse:
    """
    Impulse responses of a matrix of row-major elements.
    """
def input_output_linearize(system: AffineFoSystem, x0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], tol: typing.SupportsFloat | typing.SupportsIndex, rank_tol: typing.SupportsFloat | typing.SupportsIndex) -> LinearizingControl:
    ...
def input_state_linearize(system: AffineFoSystem, x0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], tol: typing.SupportsFloat | typing.SupportsIndex, rank_tol: typing.SupportsFloat | typing.SupportsIndex, A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"] | None = None) -> LinearizingControl:
    ...
def integer_fopdt(plant: Fopdt) -> IntegerFopdt:
    ...
def invariant_phase_margin_design(g_hat: Fotf, time_constant: typing.SupportsFloat | typing.SupportsIndex, beta: typing.SupportsFloat | typing.SupportsIndex, omega_c: typing.SupportsFloat | typing.SupportsIndex, phase_margin: typing.SupportsFloat | typing.SupportsIndex, lambda_min: typing.SupportsFloat | typing.SupportsIndex = 0.01, lambda_max: typing.SupportsFloat | typing.SupportsIndex = 1.99) -> InvariantPhaseMarginDesign:
    ...
def invert_laplace_fo(num_coef: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], num_exp: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], den_coef: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], den_exp: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], s_power: typing.SupportsInt | typing.SupportsIndex, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], method: str = 'talbot', nodes: typing.SupportsInt | typing.SupportsIndex = 0, abscissa: typing.SupportsFloat | typing.SupportsIndex = 0.0, tol: typing.SupportsFloat | typing.SupportsIndex = 1e-08) -> InverseLaplaceResult:
    """
    Inverse Laplace transform of sum b s^beta / (s^k sum a s^alpha) at t >= 0.
    """
def irid(alpha: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex, order: typing.SupportsInt | typing.SupportsIndex, samples: typing.SupportsInt | typing.SupportsIndex = 1000) -> DiscreteTf:
    ...
def jacobian_linearization(system: AffineFoSystem, x0: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], u0: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> JacobianLinearization:
    ...
def lagrange_fractional_delay(delay: typing.SupportsFloat | typing.SupportsIndex, order: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
def levy_pso(cost: collections.abc.Callable[[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]], typing.SupportsFloat | typing.SupportsIndex], lower: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], upper: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], initial: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], options: dict) -> dict:
    ...
def linearize_chuck_heater(y0: typing.SupportsFloat | typing.SupportsIndex, u_min: typing.SupportsFloat | typing.SupportsIndex, u_max: typing.SupportsFloat | typing.SupportsIndex, power_min: typing.SupportsFloat | typing.SupportsIndex, power_max: typing.SupportsFloat | typing.SupportsIndex) -> ChuckHeaterLinearization:
    ...
def lubich_weights(order: typing.SupportsFloat | typing.SupportsIndex, n: typing.SupportsInt | typing.SupportsIndex, bdf_order: typing.SupportsInt | typing.SupportsIndex = 2) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
def mantegna_sigma(index: typing.SupportsFloat | typing.SupportsIndex) -> float:
    ...
def matching_input_impedance(options: PlasmaCaseOptions, capacitance: typing.SupportsFloat | typing.SupportsIndex, plasma: complex | typing.SupportsComplex | typing.SupportsFloat | typing.SupportsIndex) -> complex:
    ...
def matching_load_power(options: PlasmaCaseOptions, capacitance: typing.SupportsFloat | typing.SupportsIndex, plasma: complex | typing.SupportsComplex | typing.SupportsFloat | typing.SupportsIndex) -> float:
    ...
def matching_reflection(options: PlasmaCaseOptions, capacitance: typing.SupportsFloat | typing.SupportsIndex, plasma: complex | typing.SupportsComplex | typing.SupportsFloat | typing.SupportsIndex) -> complex:
    ...
def matsuda(alpha: typing.SupportsFloat | typing.SupportsIndex, omega_b: typing.SupportsFloat | typing.SupportsIndex, omega_h: typing.SupportsFloat | typing.SupportsIndex, order: typing.SupportsInt | typing.SupportsIndex) -> Zpk:
    ...
def mittag_leffler_complex(z: typing.Annotated[numpy.typing.ArrayLike, numpy.complex128], alpha: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], beta: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], gamma: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
    """
    E^gamma_{alpha,beta}(z) element-wise for complex 1-D z.
    """
def mittag_leffler_derivative_complex(z: typing.Annotated[numpy.typing.ArrayLike, numpy.complex128], alpha: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], beta: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], gamma: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
    """
    d/dz E^gamma_{alpha,beta}(z) element-wise for complex 1-D z.
    """
def mittag_leffler_derivative_real(z: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], alpha: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], beta: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], gamma: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    d/dz E^gamma_{alpha,beta}(z) element-wise for real 1-D z.
    """
def mittag_leffler_matrix_complex(a: numpy.ndarray, alpha: typing.SupportsFloat | typing.SupportsIndex, beta: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, n]"]:
    """
    E_{alpha,beta}(A) for a complex square A.
    """
def mittag_leffler_matrix_real(a: numpy.ndarray, alpha: typing.SupportsFloat | typing.SupportsIndex, beta: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    E_{alpha,beta}(A) for a real square A.
    """
def mittag_leffler_real(z: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], alpha: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], beta: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], gamma: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    E^gamma_{alpha,beta}(z) element-wise for real 1-D z; parameters of length 1 or len(z).
    """
def model_response(structure: str, params: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], dt: typing.SupportsFloat | typing.SupportsIndex, n_samples: typing.SupportsInt | typing.SupportsIndex, u: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
def model_step_response(structure: str, params: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
def mpc_model_from_fode(A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], B: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], C: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], D: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], alpha: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], Ts: typing.SupportsFloat | typing.SupportsIndex, tol: typing.SupportsFloat | typing.SupportsIndex = 1e-08, window: typing.SupportsInt | typing.SupportsIndex = 8, horizon_steps: typing.SupportsFloat | typing.SupportsIndex = 100000.0, substeps: typing.SupportsInt | typing.SupportsIndex = 4) -> MpcModel:
    ...
def mpc_model_from_fotf(G: Fotf, Ts: typing.SupportsFloat | typing.SupportsIndex, method: str = 'kernel', tol: typing.SupportsFloat | typing.SupportsIndex = 1e-08, window: typing.SupportsInt | typing.SupportsIndex = 8, horizon_steps: typing.SupportsFloat | typing.SupportsIndex = 100000.0, substeps: typing.SupportsInt | typing.SupportsIndex = 4, omega_b: typing.SupportsFloat | typing.SupportsIndex = 0.001, omega_h: typing.SupportsFloat | typing.SupportsIndex = 0.0, order: typing.SupportsInt | typing.SupportsIndex = 5) -> MpcModel:
    ...
def mpc_model_from_state_space(A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], B: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], C: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], D: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], Ts: typing.SupportsFloat | typing.SupportsIndex, continuous: bool = False) -> MpcModel:
    ...
def mpc_model_from_tf_matrix(P: TfMatrix, Ts: typing.SupportsFloat | typing.SupportsIndex, method: str = 'kernel', tol: typing.SupportsFloat | typing.SupportsIndex = 1e-08, window: typing.SupportsInt | typing.SupportsIndex = 8, horizon_steps: typing.SupportsFloat | typing.SupportsIndex = 100000.0, substeps: typing.SupportsInt | typing.SupportsIndex = 4, omega_b: typing.SupportsFloat | typing.SupportsIndex = 0.001, omega_h: typing.SupportsFloat | typing.SupportsIndex = 0.0, order: typing.SupportsInt | typing.SupportsIndex = 5) -> MpcModel:
    ...
def mpc_model_switched(positive: TfMatrix, negative: TfMatrix, Ts: typing.SupportsFloat | typing.SupportsIndex, method: str = 'kernel', tol: typing.SupportsFloat | typing.SupportsIndex = 1e-08, window: typing.SupportsInt | typing.SupportsIndex = 8, horizon_steps: typing.SupportsFloat | typing.SupportsIndex = 100000.0, substeps: typing.SupportsInt | typing.SupportsIndex = 4, omega_b: typing.SupportsFloat | typing.SupportsIndex = 0.001, omega_h: typing.SupportsFloat | typing.SupportsIndex = 0.0, order: typing.SupportsInt | typing.SupportsIndex = 5) -> MpcModel:
    ...
def nlopt_version() -> str:
    """
    Version of the linked NLopt.
    """
def optimal_capacitance(options: PlasmaCaseOptions, plasma: complex | typing.SupportsComplex | typing.SupportsFloat | typing.SupportsIndex) -> MatchingOptimum:
    ...
def optimize_fopid(plant: Fotf, criterion: str = 'iae', setpoint_weight: typing.SupportsFloat | typing.SupportsIndex = 1.0, load_weight: typing.SupportsFloat | typing.SupportsIndex = 0.0, t_final: typing.SupportsFloat | typing.SupportsIndex = 0.0, form: str = 'fopi', ms_max: typing.SupportsFloat | typing.SupportsIndex = 0.0, u_max: typing.SupportsFloat | typing.SupportsIndex = 0.0, max_evaluations: typing.SupportsInt | typing.SupportsIndex = 600, max_seconds: typing.SupportsFloat | typing.SupportsIndex = 60.0, global_algorithm: str = 'GN_ISRES', local_algorithm: str = 'auto', lambda_min: typing.SupportsFloat | typing.SupportsIndex = 0.5, lambda_max: typing.SupportsFloat | typing.SupportsIndex = 1.5, mu_min: typing.SupportsFloat | typing.SupportsIndex = 0.3, mu_max: typing.SupportsFloat | typing.SupportsIndex = 1.0, gain_range: typing.SupportsFloat | typing.SupportsIndex = 30.0, filter_ratio: typing.SupportsFloat | typing.SupportsIndex = 10.0, seed: typing.SupportsInt | typing.SupportsIndex = 1, initial: FoPid = None) -> OptimalTuning:
    ...
def order_indices(structure: str) -> list[int]:
    ...
def oustaloup(alpha: typing.SupportsFloat | typing.SupportsIndex, omega_b: typing.SupportsFloat | typing.SupportsIndex, omega_h: typing.SupportsFloat | typing.SupportsIndex, order: typing.SupportsInt | typing.SupportsIndex) -> Zpk:
    ...
def parameter_names(structure: str) -> list[str]:
    ...
def pd_power(kp: typing.SupportsFloat | typing.SupportsIndex, kd: typing.SupportsFloat | typing.SupportsIndex, mu: typing.SupportsFloat | typing.SupportsIndex, tf: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> FoPid:
    ...
def physical_violation(structure: str, params: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> str:
    ...
def pi_power(kp: typing.SupportsFloat | typing.SupportsIndex, ki: typing.SupportsFloat | typing.SupportsIndex, lam: typing.SupportsFloat | typing.SupportsIndex) -> FoPid:
    ...
def plasma_impedance(options: PlasmaCaseOptions, temperature: typing.SupportsFloat | typing.SupportsIndex, pressure: typing.SupportsFloat | typing.SupportsIndex, gas_flow: typing.SupportsFloat | typing.SupportsIndex) -> complex:
    ...
def plasma_power_sweep(options: PlasmaCaseOptions, recipes: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"], capacitance: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def prbs(n_bits: typing.SupportsInt | typing.SupportsIndex, periods: typing.SupportsInt | typing.SupportsIndex, hold: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
def product_integration_weights(order: typing.SupportsFloat | typing.SupportsIndex, n: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
def realize_element(element: Fotf, dt: typing.SupportsFloat | typing.SupportsIndex, omega_b: typing.SupportsFloat | typing.SupportsIndex = 0.001, omega_h: typing.SupportsFloat | typing.SupportsIndex | None = None, order: typing.SupportsInt | typing.SupportsIndex = 5, method: FractionalApprox = FractionalApprox.oustaloup, delay_order: typing.SupportsInt | typing.SupportsIndex = 3, points: typing.SupportsInt | typing.SupportsIndex = 200) -> RealizedElement:
    ...
def refine_fopdt(initial: FopdtEstimate, cycles: collections.abc.Sequence[LimitCycle], biased: collections.abc.Sequence[bool], fixed_alpha: typing.SupportsFloat | typing.SupportsIndex, max_evaluations: typing.SupportsInt | typing.SupportsIndex, n_harmonics: typing.SupportsInt | typing.SupportsIndex, use_dc: bool, fixed_K: bool = False) -> FopdtEstimate:
    ...
def refined_oustaloup(alpha: typing.SupportsFloat | typing.SupportsIndex, omega_b: typing.SupportsFloat | typing.SupportsIndex, omega_h: typing.SupportsFloat | typing.SupportsIndex, order: typing.SupportsInt | typing.SupportsIndex, b: typing.SupportsFloat | typing.SupportsIndex = 10.0, d: typing.SupportsFloat | typing.SupportsIndex = 9.0) -> Zpk:
    ...
def relay_describing_function(parameters: RelayParameters, amplitude: typing.SupportsFloat | typing.SupportsIndex, omega: typing.SupportsFloat | typing.SupportsIndex) -> complex:
    ...
def relay_describing_function_phase(parameters: RelayParameters, amplitude: typing.SupportsFloat | typing.SupportsIndex, omega: typing.SupportsFloat | typing.SupportsIndex) -> float:
    ...
def relay_experiment_fotf(plant: Fotf, dt: typing.SupportsFloat | typing.SupportsIndex, noise_std: typing.SupportsFloat | typing.SupportsIndex, seed: typing.SupportsInt | typing.SupportsIndex, relay: RelayParameters, t_max: typing.SupportsFloat | typing.SupportsIndex, u0: typing.SupportsFloat | typing.SupportsIndex, reference: typing.SupportsFloat | typing.SupportsIndex, baseline_samples: typing.SupportsInt | typing.SupportsIndex, sign: typing.SupportsInt | typing.SupportsIndex, auto_threshold: typing.SupportsFloat | typing.SupportsIndex, y_min: typing.SupportsFloat | typing.SupportsIndex, y_max: typing.SupportsFloat | typing.SupportsIndex, u_min: typing.SupportsFloat | typing.SupportsIndex, u_max: typing.SupportsFloat | typing.SupportsIndex, max_switches: typing.SupportsInt | typing.SupportsIndex, min_periods: typing.SupportsInt | typing.SupportsIndex, settle_periods: typing.SupportsInt | typing.SupportsIndex, rtol: typing.SupportsFloat | typing.SupportsIndex, n_harmonics: typing.SupportsInt | typing.SupportsIndex, max_periods: typing.SupportsInt | typing.SupportsIndex, min_samples_per_period: typing.SupportsInt | typing.SupportsIndex = 16) -> dict:
    ...
def relay_experiment_source(source: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex, relay: RelayParameters, t_max: typing.SupportsFloat | typing.SupportsIndex, u0: typing.SupportsFloat | typing.SupportsIndex, reference: typing.SupportsFloat | typing.SupportsIndex, baseline_samples: typing.SupportsInt | typing.SupportsIndex, sign: typing.SupportsInt | typing.SupportsIndex, auto_threshold: typing.SupportsFloat | typing.SupportsIndex, y_min: typing.SupportsFloat | typing.SupportsIndex, y_max: typing.SupportsFloat | typing.SupportsIndex, u_min: typing.SupportsFloat | typing.SupportsIndex, u_max: typing.SupportsFloat | typing.SupportsIndex, max_switches: typing.SupportsInt | typing.SupportsIndex, min_periods: typing.SupportsInt | typing.SupportsIndex, settle_periods: typing.SupportsInt | typing.SupportsIndex, rtol: typing.SupportsFloat | typing.SupportsIndex, n_harmonics: typing.SupportsInt | typing.SupportsIndex, max_periods: typing.SupportsInt | typing.SupportsIndex, min_samples_per_period: typing.SupportsInt | typing.SupportsIndex = 16) -> dict:
    ...
def rga_frequency(sys: TfMatrix, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> numpy.typing.NDArray[numpy.complex128]:
    ...
def rga_gains(gains: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def rga_pairing(rga: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"]) -> RgaPairing:
    ...
def rga_pairing_system(sys: TfMatrix, omega: typing.SupportsFloat | typing.SupportsIndex | None = None) -> RgaPairing:
    ...
def rga_static(sys: TfMatrix) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def run_compensated_loop(controller: FoPid, options: FoPidBlockOptions, compensation: str, inverse: StaticInverse | None, gains: NonlinearGains | None, gain_kind: str, plant: ChuckHeater, reference: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> CompensatedLoopRun:
    ...
@typing.overload
def run_esc(process: collections.abc.Callable[[float], typing.SupportsFloat | typing.SupportsIndex], esc: SlidingModeEsc, steps: typing.SupportsInt | typing.SupportsIndex) -> EscResponse:
    ...
@typing.overload
def run_esc(process: collections.abc.Callable[[float], typing.SupportsFloat | typing.SupportsIndex], esc: SinusoidalEsc, steps: typing.SupportsInt | typing.SupportsIndex) -> EscResponse:
    ...
def run_ilc(plant: typing.Any, reference: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], trials: typing.SupportsInt | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex, options: IlcOptions, noise_std: typing.SupportsFloat | typing.SupportsIndex = 0.0, seed: typing.SupportsInt | typing.SupportsIndex = 0, u0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = ...) -> IlcRun:
    ...
@typing.overload
def run_plasma_esc(options: PlasmaCaseOptions, esc: SlidingModeEsc, duration: typing.SupportsFloat | typing.SupportsIndex) -> PlasmaEscResult:
    ...
@typing.overload
def run_plasma_esc(options: PlasmaCaseOptions, esc: SinusoidalEsc, duration: typing.SupportsFloat | typing.SupportsIndex) -> PlasmaEscResult:
    ...
def sheet_preimages(sigma: typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"], order: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
    """
    First-sheet solutions s of s^order = sigma for each sigma, concatenated.
    """
def simc(plant: Fopdt, tau_c: typing.SupportsFloat | typing.SupportsIndex = -1.0) -> RuleTuning:
    ...
def simplified_decoupler(sys: TfMatrix) -> Decoupler:
    ...
def simulate_loop(plant: Fotf, controller: FoPid, options: FoPidBlockOptions, reference: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], disturbance: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], memory: str = 'bounded', tol: typing.SupportsFloat | typing.SupportsIndex = 1e-10, window: typing.SupportsInt | typing.SupportsIndex = 16, delay_order: typing.SupportsInt | typing.SupportsIndex = 3) -> LoopSimulation:
    ...
def simulate_rational(A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], B: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], C: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], D: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], alpha: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], u: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], x0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], dx0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], omega_b: typing.SupportsFloat | typing.SupportsIndex, omega_h: typing.SupportsFloat | typing.SupportsIndex, order: typing.SupportsInt | typing.SupportsIndex, method: str, rtol: typing.SupportsFloat | typing.SupportsIndex, atol: typing.SupportsFloat | typing.SupportsIndex, max_steps: typing.SupportsInt | typing.SupportsIndex) -> dict:
    """
    Oustaloup realization of each 1/s^alpha_i integrated by SUNDIALS CVODE (BDF); 0 = default band/order.
    """
def simulate_rational_callable(rhs: collections.abc.Callable, n_states: typing.SupportsInt | typing.SupportsIndex, n_inputs: typing.SupportsInt | typing.SupportsIndex, alpha: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], output: typing.Any, n_outputs: typing.SupportsInt | typing.SupportsIndex, jac: typing.Any, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], u: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], x0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], dx0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], omega_b: typing.SupportsFloat | typing.SupportsIndex, omega_h: typing.SupportsFloat | typing.SupportsIndex, order: typing.SupportsInt | typing.SupportsIndex, method: str, rtol: typing.SupportsFloat | typing.SupportsIndex, atol: typing.SupportsFloat | typing.SupportsIndex, max_steps: typing.SupportsInt | typing.SupportsIndex) -> dict:
    """
    simulate_rational for a Python right-hand side (slow path: Python calls per CVODE evaluation).
    """
def sos_frequency_response(sos: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"], dt: typing.SupportsFloat | typing.SupportsIndex, omega: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
    ...
def ss_controllability_gramian(A: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"], B: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"], alpha: typing.SupportsFloat | typing.SupportsIndex, horizon: typing.SupportsFloat | typing.SupportsIndex, levels: typing.SupportsInt | typing.SupportsIndex = 40, nodes: typing.SupportsInt | typing.SupportsIndex = 16) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def ss_controllability_matrix(A: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"], B: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def ss_observability_gramian(A: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"], C: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"], alpha: typing.SupportsFloat | typing.SupportsIndex, horizon: typing.SupportsFloat | typing.SupportsIndex, levels: typing.SupportsInt | typing.SupportsIndex = 40, nodes: typing.SupportsInt | typing.SupportsIndex = 16) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def ss_observability_matrix(A: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"], C: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def ss_step_response(A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], B: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], C: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], D: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], alpha: typing.SupportsFloat | typing.SupportsIndex, t: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> TimeResponse:
    """
    Exact unit-step responses (one per input) of D^alpha x = A x + B u, y = C x + D u from rest.
    """
def stair_input(u_low: typing.SupportsFloat | typing.SupportsIndex, u_high: typing.SupportsFloat | typing.SupportsIndex, n_steps: typing.SupportsInt | typing.SupportsIndex, hold: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    ...
def stair_levels(u: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], y: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], tail_fraction: typing.SupportsFloat | typing.SupportsIndex) -> dict:
    ...
def step_metrics(t: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], y: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], u: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], final_value: typing.SupportsFloat | typing.SupportsIndex, settling_threshold: typing.SupportsFloat | typing.SupportsIndex = 0.02, rise_low: typing.SupportsFloat | typing.SupportsIndex = 0.1, rise_high: typing.SupportsFloat | typing.SupportsIndex = 0.9) -> StepMetrics:
    ...
@typing.overload
def step_response(sys: typing.Any, t: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], method: str = 'auto', nodes: typing.SupportsInt | typing.SupportsIndex = 0, tol: typing.SupportsFloat | typing.SupportsIndex = 1e-08) -> TimeResponse:
    """
    Step response of a Fotf or FotfSum.
    """
@typing.overload
def step_response(elements: collections.abc.Sequence, noutputs: typing.SupportsInt | typing.SupportsIndex, ninputs: typing.SupportsInt | typing.SupportsIndex, t: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], method: str = 'auto', nodes: typing.SupportsInt | typing.SupportsIndex = 0, tol: typing.SupportsFloat | typing.SupportsIndex = 1e-08) -> TimeResponse:
    """
    Step responses of a matrix of row-major elements.
    """
def sundials_version() -> str:
    """
    Version of the linked SUNDIALS.
    """
def talbot_contour(t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], nodes: typing.SupportsInt | typing.SupportsIndex = 16, mu_scale: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, n]"]]:
    """
    Nodes S and weights W (n_t x (nodes + 1)) with f(t_i) = Im sum_k W[i, k] F(S[i, k]).
    """
def tf_to_sos(num: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], den: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def tune_decentralized(plant: TfMatrix, decoupler: typing.Any, specs: collections.abc.Sequence[FrequencySpecs], form: str = 'fopi', lambda_min: typing.SupportsFloat | typing.SupportsIndex = 0.01, lambda_max: typing.SupportsFloat | typing.SupportsIndex = 1.99, mu_min: typing.SupportsFloat | typing.SupportsIndex = 0.01, mu_max: typing.SupportsFloat | typing.SupportsIndex = 1.99, derivative_filter: typing.SupportsFloat | typing.SupportsIndex = 0.0, starts_per_order: typing.SupportsInt | typing.SupportsIndex = 5, max_evaluations: typing.SupportsInt | typing.SupportsIndex = 600, rga_pairing: bool = False) -> DecentralizedDesign:
    """
    Decentralized FO-PI(D) tuning on the decoupled diagonal (private; use fracpp.control.tune_decentralized).
    """
def tune_fopi(plant: typing.Any, specs: FrequencySpecs, lambda_min: typing.SupportsFloat | typing.SupportsIndex = 0.01, lambda_max: typing.SupportsFloat | typing.SupportsIndex = 1.99, lam: typing.SupportsFloat | typing.SupportsIndex = ..., plant_sign: typing.SupportsInt | typing.SupportsIndex = 0) -> TuningResult:
    ...
def tune_fopi_from_relay(omega: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], response: collections.abc.Sequence[complex | typing.SupportsComplex | typing.SupportsFloat | typing.SupportsIndex], phase_margin: typing.SupportsFloat | typing.SupportsIndex, phase_slope: typing.SupportsFloat | typing.SupportsIndex = ..., plant_sign: typing.SupportsInt | typing.SupportsIndex = 0, lambda_min: typing.SupportsFloat | typing.SupportsIndex = 0.01, lambda_max: typing.SupportsFloat | typing.SupportsIndex = 1.99, omega_c: typing.SupportsFloat | typing.SupportsIndex = ...) -> TuningResult:
    ...
def tune_fopid(plant: typing.Any, specs: FrequencySpecs, lambda_min: typing.SupportsFloat | typing.SupportsIndex = 0.01, lambda_max: typing.SupportsFloat | typing.SupportsIndex = 1.99, mu_min: typing.SupportsFloat | typing.SupportsIndex = 0.01, mu_max: typing.SupportsFloat | typing.SupportsIndex = 1.99, lam: typing.SupportsFloat | typing.SupportsIndex = ..., derivative_filter: typing.SupportsFloat | typing.SupportsIndex = 0.0, starts_per_order: typing.SupportsInt | typing.SupportsIndex = 5, max_evaluations: typing.SupportsInt | typing.SupportsIndex = 600, plant_sign: typing.SupportsInt | typing.SupportsIndex = 0) -> TuningResult:
    ...
def tustin_sos(system: Zpk, dt: typing.SupportsFloat | typing.SupportsIndex, prewarp_omega: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def validate_times(t: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> None:
    """
    Raises ValueError for empty, non-finite or negative times.
    """
def version() -> str:
    """
    fracpp's version.
    """
def zpk_to_sos(zeros: typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"], poles: typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"], gain: typing.SupportsFloat | typing.SupportsIndex, delay: typing.SupportsInt | typing.SupportsIndex = 0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
COMPANION_MAX_DEGREE: int = 300
PELTIER_MAX_FRAME: int = 64
PELTIER_MAX_PAYLOAD: int = 59
PELTIER_PROTOCOL_VERSION: int = 1
