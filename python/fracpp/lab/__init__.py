"""The Peltier platform from Python: connect to the board or its emulator over the serial
protocol, run experiments in real time, record everything.

>>> import fracpp.lab as lab
>>> with lab.connect("emulator", speed=20) as board:
...     result = lab.step_test(board, input=0, amplitude=80, duration=60, period=0.5)
"""
from ._peltier import (PeltierClient, PeltierCrcError, PeltierEmulator, PeltierError,  # noqa: F401
                       PeltierFaultError, PeltierSample, PeltierStatusError,
                       PeltierTimeoutError, PeltierVersionError)
from .loop import OVERRUN_POLICIES, LoopOverrunError, LoopStats, RealTimeLoop  # noqa: F401
from .historian import COLUMNS, Historian, load_run  # noqa: F401
from .board import (Board, Channel, ClockRateWarning, NoPortError, check_clock,  # noqa: F401
                    connect, find_ports)
from . import experiments, plotting  # noqa: F401
from .experiments import (ExperimentResult, OutputClippedWarning, ambient_check,  # noqa: F401
                          prbs_sequence, prbs_test, relay_test, run_open_loop, stair_test,
                          step_test)
from .plotting import LivePlot  # noqa: F401
from .mpc_study import (AMBIENT_C, COOLING, HEATING, REFERENCE_C, TS, U_LIMIT,  # noqa: F401
                        BoardPlatform, DecentralizedPi, IntegerFit, MpcStudy, SimulatedPlatform,
                        StepMetrics, StudyRun, decentralized_pi, fit_integer_models,
                        run_mpc_study, run_study_loop, step_metrics)
from .control import ControlRun, IdentifiedElement, identify_element, loop_model, predict_run, run_controller  # noqa: F401,E501

__all__ = ["connect", "find_ports", "Board", "Channel", "NoPortError", "ClockRateWarning",
           "check_clock", "OutputClippedWarning",
           "RealTimeLoop", "LoopStats", "LoopOverrunError", "OVERRUN_POLICIES",
           "Historian", "load_run", "COLUMNS",
           "ExperimentResult", "run_open_loop", "ambient_check", "step_test", "stair_test",
           "prbs_test", "prbs_sequence", "relay_test", "LivePlot",
           "PeltierClient", "PeltierSample", "PeltierEmulator", "PeltierError",
           "PeltierTimeoutError", "PeltierCrcError", "PeltierVersionError", "PeltierStatusError",
           "PeltierFaultError",
           "run_mpc_study", "MpcStudy", "StudyRun", "run_study_loop", "step_metrics", "StepMetrics",
           "fit_integer_models", "IntegerFit", "decentralized_pi", "DecentralizedPi",
           "SimulatedPlatform", "BoardPlatform", "TS", "AMBIENT_C", "REFERENCE_C", "U_LIMIT",
           "COOLING", "HEATING"]
from .validation import ValidationResult, fit_percent, validate_model, validate_record  # noqa: F401,E402
from .design import ControllerDesign, DesignResult, design_controllers  # noqa: F401,E402
from .closed_loop import ClosedLoopRun, RunsResult, Scenario, run_closed_loop, run_controllers  # noqa: F401,E402,E501

__all__ += ["ValidationResult", "fit_percent", "validate_model", "validate_record",
            "ControllerDesign", "DesignResult", "design_controllers", "ClosedLoopRun", "RunsResult",
            "Scenario", "run_closed_loop", "run_controllers"]
