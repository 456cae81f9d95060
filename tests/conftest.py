import os

# the tests run Exudyn's range-checked build (multibody_model/_exudyn.py); test_multibody checks
# that the fast build the CLI uses gives the same numbers
os.environ.setdefault("CCATMD_EXUDYN_FAST", "0")

import numpy as np
import pytest

from turbine import load_turbine
from turbine.devices import make_devices


@pytest.fixture(scope="session")
def nrel():
    return load_turbine()


@pytest.fixture(scope="session")
def nrel_elastodyn_shapes():
    return load_turbine(mode_shape_source="elastodyn")


@pytest.fixture
def rng():
    return np.random.default_rng(20141213)


def devices(kind, turbine, **kw):
    return make_devices(kind, turbine, **kw)


# --- the validation suite: `pytest -m validation [--validation-plan quick|full]` ------------------
def pytest_addoption(parser):
    parser.addoption("--validation-plan", default="quick", choices=("quick", "full"),
                     help="the plan `pytest -m validation` runs once (default quick)")
    parser.addoption("--validation-out", default=None, help="folder for its report.md and validate.rrd")
    parser.addoption("--validation-reduced", default="paper", choices=("paper", "improved"),
                     help="the reduced model the validation suite checks (default paper)")


def _validation_selected(config) -> bool:
    from _pytest.mark.expression import Expression
    expr = config.getoption("markexpr") or ""
    return bool(expr) and Expression.compile(expr).evaluate(lambda name, **kw: name == "validation")


def _validation_run(config):
    """Run the chosen plan once per session (both models, every check), writing its outputs."""
    if not hasattr(config, "_ccatmd_validation"):
        import dataclasses
        import tempfile
        from pathlib import Path

        from validation.checks import ValidationPlan, run_validation
        from validation.cli import write_validation_outputs
        from validation.parallel import default_workers
        plan_name = config.getoption("--validation-plan")
        plan = ValidationPlan.quick() if plan_name == "quick" else ValidationPlan()
        reduced = config.getoption("--validation-reduced")
        plan = dataclasses.replace(plan, reduced=reduced)
        if reduced != "paper":
            plan_name = f"{plan_name}-{reduced}"
        out = Path(config.getoption("--validation-out") or tempfile.mkdtemp(prefix="ccatmd-validation-"))
        out.mkdir(parents=True, exist_ok=True)
        v = run_validation(load_turbine(), plan, verbose=True, workers=default_workers())
        rrd = write_validation_outputs(v, out, plan.seed)
        config._ccatmd_validation = dict(plan=plan_name, v=v, report=out / "report.md", rrd=rrd)
    return config._ccatmd_validation


def pytest_generate_tests(metafunc):
    if "validation_check" not in metafunc.fixturenames:
        return
    if not _validation_selected(metafunc.config):
        metafunc.parametrize("validation_check", [], ids=[])
        return
    from validation.known_failures import KNOWN_FAILURES
    run = _validation_run(metafunc.config)
    known = KNOWN_FAILURES.get(run["plan"], {})
    params = []
    for c in run["v"]["checks"]:
        if c.indicative:
            continue          # not part of the verdict on this record length
        marks = [pytest.mark.xfail(strict=True, reason=known[c.name])] if c.name in known else []
        params.append(pytest.param(c, id=c.name, marks=marks))
    metafunc.parametrize("validation_check", params)


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    run = getattr(config, "_ccatmd_validation", None)
    if run:
        terminalreporter.write_line(f"ccatmd validation ({run['plan']} plan): report {run['report']}, "
                                    f"recording {run['rrd']}, full arrays {run['rrd'].with_suffix('.parquet')}")


# --- synthetic runs for the families of checks (tests/test_checks_*.py) ----------------------------
@pytest.fixture
def make_result():
    """A factory of SimulationResults with given series: make_result(t, q1_in=..., d1=..., ...);
    DOFs not given are zero, cable_tension (3, n_t) defaults to zeros."""
    from turbine.result import ACTUATOR_NAMES, DOF_NAMES, SimulationResult

    def make(t, model="reduced", cable_tension=None, u=None, meta=None, failed=False, **series):
        q = np.zeros((len(DOF_NAMES), t.size))
        for name, x in series.items():
            q[DOF_NAMES.index(name)] = x
        return SimulationResult(model, t, q, np.zeros_like(q), DOF_NAMES,
                                np.zeros((len(ACTUATOR_NAMES), t.size)) if u is None else u, ACTUATOR_NAMES,
                                np.zeros((3, t.size)), np.zeros((3, t.size)) if cable_tension is None else cable_tension,
                                meta=dict(meta or {}), failed=failed)
    return make


# --- the fast tier on every core (pytest -n auto --dist loadgroup) ---------------------------
_MODULE_FIXTURE = "scope=\"module\""


def pytest_collection_modifyitems(config, items):
    """Tests of a module with a module-scoped fixture stay on one xdist worker (the fixture is
    built once); every other test goes to whichever worker is free."""
    shares = {}
    for item in items:
        path = item.path
        if path not in shares:
            shares[path] = _MODULE_FIXTURE in path.read_text(encoding="utf-8", errors="replace")
        if shares[path]:
            item.add_marker(pytest.mark.xdist_group(path.stem))


def pytest_configure(config):
    """With xdist workers, compile the reduced model's numba kernels once here in the controller
    before they start (about 30 s cold): each worker, and each process a test starts, then loads
    them from numba's cache instead of compiling them again at the same time."""
    if hasattr(config, "workerinput") or not getattr(config.option, "numprocesses", None):
        return
    from reduced_model import simulate
    from validation.runs import RunOptions, build_case
    turbine = load_turbine()
    for aero in ("one-way", "two-way"):
        case, _, _ = build_case(turbine, RunOptions(device="ccatmd", duration_s=2.0, aero=aero, weights="paper"))
        simulate(case)
