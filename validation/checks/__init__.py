"""The cross-checks of `ccatmd validate`: where the reduced model agrees with the multibody model.

Every check has a value, a reference, a tolerance (tolerances.py: its reason and where its number
comes from) and a verdict. Findings (which cable model the multibody follows, the size of the
effects the reduced model neglects) are reported beside the checks, with numbers, not verdicts.

One module per family of checks, each a function of a few runs: frequencies.py (and Campbell),
responses.py, control.py (reductions, strokes, detuning), cable.py, two_way_damping.py,
formulations.py (floating-frame against geometrically exact blade); metrics.py the statistics
they compare, findings.py the findings no family owns, plan.py what runs, runner.py the run.
"""
from .control import detuning_table
from .metrics import BANDS_HZ, PEAK_RANGES_HZ, bands_for, peak_frequency, reduction_percent, response_metrics
from .plan import FULL_RECORD_S, STATISTICAL_PREFIXES, ValidationPlan
from .runner import run_validation
from .tolerances import TOLERANCES, Check

__all__ = ["Check", "TOLERANCES", "ValidationPlan", "run_validation", "response_metrics", "reduction_percent",
           "bands_for", "peak_frequency", "detuning_table", "FULL_RECORD_S", "STATISTICAL_PREFIXES", "BANDS_HZ",
           "PEAK_RANGES_HZ"]
