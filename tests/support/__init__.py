"""Shared test support: systems with known answers, used by the tests and the benchmarks.

- :mod:`support.hb_systems`: Duffing, NLvib's 2-DOF cubic chain and other systems with closed
  forms or published values, as ``MechanicalSystem`` objects for the solvers.
- :mod:`support.analytic_bearing`: ``InverseSquareBearing``, a closed-form axial force law
  with the shape of a film (a test double for ``BearingCurves``).
- :mod:`support.inverse_square_kind`: that law as a bearing kind of the case schema
  (``kind = "inverse-square"``, registered on import): the bearing-kind seam's test kind.
- :mod:`support.power_law_bearing`: ``PowerSide``, ``PowerLawBearing``, ``LinearLaw``:
  isoviscous free-tilt side laws W ∝ 1/(h + a)² with exact derivatives (chain and pivot tests).
- :mod:`support.wide_slider`: the exact infinitely wide pivoted plane slider (1-D Reynolds by
  quadrature: forces, 2×2 K and C) and the wide sector pads of the pad solver approaching it.
- :mod:`support.small_case`: ``SMALL_RIG_CASE``, a small, fast case file's text for the
  command-line tests.

Import as ``from support.hb_systems import ...`` (``tests/`` is put on ``sys.path`` by
``tests/conftest.py``; benchmarks insert it themselves).
"""
