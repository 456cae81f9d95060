"""The validation suite: every named check of `ccatmd validate` as a pytest test.

`pytest -m validation [--validation-plan quick|full] [--junitxml v.xml]` runs the plan once (both
models) and yields one test per check, named by the check; known honest failures are xfail
(strict) with the finding that explains them (validation/known_failures.py)."""
import pytest


@pytest.mark.validation
def test_check(validation_check):
    c = validation_check
    assert c.passed, (f"{c.name}: value {c.value:.6g} {c.unit} vs reference {c.reference:.6g}, tolerance "
                      f"{c.tolerance:g} ({c.kind}); {c.reason} [tolerance from: {c.source}]"
                      + (f"; {c.note}" if c.note else ""))
