"""Time integrators that know nothing of drilling.

A model implements ``SecondOrderProblem`` (M a + g(t, q, v) = 0 with tangents K = dg/dq,
C = dg/dv); a solver is a frozen dataclass with ``init(problem, t0, q0, v0) -> state`` and
``step(problem, state, dt) -> (state, status)``.
"""
from drillstring.integrators.base import (IntegratorState, NewtonOptions, Solution, StepControl,
                                          StepStatus, TimeStepError, integrate)
from drillstring.integrators.central_difference import CentralDifference, max_frequency
from drillstring.integrators.generalized_alpha import GeneralizedAlpha
from drillstring.integrators.problem import LinearProblem, SecondOrderProblem

__all__ = ["CentralDifference", "GeneralizedAlpha", "IntegratorState", "LinearProblem",
           "NewtonOptions", "SecondOrderProblem", "Solution", "StepControl", "StepStatus",
           "TimeStepError", "integrate", "max_frequency"]
