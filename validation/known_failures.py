"""Checks of `ccatmd validate` that fail for a known physical reason, with the finding that
explains each (the pytest validation suite marks them xfail, strict: a check that starts to pass,
or a new failure, has to be looked at). Keyed by plan ('full', 'quick'); filled from the
numbers of the full run recorded in the README."""

KNOWN_FAILURES = {
    "full": {},
    "quick": {},
}
