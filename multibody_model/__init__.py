"""The Exudyn flexible multibody model of the same turbine (issue: the multibody model).

Not built yet: this package is a placeholder so the layout is in place. It will expose the
same entry point as the reduced model, ``simulate(case) -> SimulationResult``.
"""


def simulate(case):  # pragma: no cover - placeholder until the multibody issue lands
    raise NotImplementedError("the multibody model is not built yet")
