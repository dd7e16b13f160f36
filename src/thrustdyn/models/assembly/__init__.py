"""One assembly: named degrees of freedom, elements, and the forces and matrices they make.

Every structural model (the axial chain, the coupled and the lateral rotor) is a list of
elements on named physical DOFs, assembled here. Physical DOFs are mapped onto the free
coordinates z of the system by an incidence T (one column per coordinate: a coordinate may
move several physical DOFs together, a rigid axial shaft); a physical DOF in no coordinate is
held (the ground, always the last physical DOF, at rest; a node held by a rigid loader at its
given position). The physical positions are then

    u = T·z + h,        u' = T·z' + h',

h, h' the held DOFs' positions and velocities (zero on the free rows). The equation of motion
of the free coordinates (solvers/system.py) is

    M z'' + (C + Ω G) z' + K z + Tᵀ(K_p h + C_p h') + f_nl(u, u') = f_static + f_exc sin ωt,

with M = Tᵀ M_p T (and K, C, G alike) from the constant element matrices and f_nl the
state-dependent elements (oil films on 1-DOF and 3-DOF laws, cubic springs, Hertz pivots),
each with its exact Jacobian, evaluated for N samples at once (and, for a load varying in
time, one held state per sample). :class:`Assembly` does this; :class:`AssembledSystem` adds
the loads and is a MechanicalSystem for the solvers (static states: solvers.static).

Elements
--------
Linear (constant matrices, :class:`LinearElement`): :func:`point_mass`, :func:`spring`
(spring and dashpot, also a loader's stiffness), :func:`axial_bar`, :func:`timoshenko_beam`,
:func:`rigid_disk`, :func:`journal_support`, :func:`tilt_spring`.
Nonlinear: :class:`CubicSpring`, :class:`HertzPivot` (a pivot's point contact),
:class:`AxialFilm` (a double-sided bearing on a 1-DOF law F(x), C(x): bearing/force_law.py),
:class:`CollarFilm` (a collar on a 3-DOF law Q(q, q'): bearing/collar_law.py).
Loads: :class:`Loader` (a force on a DOF reacting on another, with its stiffness as a spring).

Modules: elements.py (the elements), assembled.py (:class:`Assembly`, :class:`HeldState`,
:func:`collar_film_forces`, :func:`collar_film_jacobians`), system.py (:class:`AssembledSystem`).
"""

from thrustdyn.lazy import lazy_exports

# name -> submodule defining it, imported on first use (PEP 562): the element definitions
# (GROUND for the case schema) load without the assembly's solvers (tests/cli/test_startup.py).
_EXPORTS = {
    "Assembly": "assembled",
    "HeldState": "assembled",
    "collar_film_forces": "assembled",
    "collar_film_jacobians": "assembled",
    "GROUND": "elements",
    "AxialFilm": "elements",
    "CollarFilm": "elements",
    "CubicSpring": "elements",
    "HertzPivot": "elements",
    "LinearElement": "elements",
    "Loader": "elements",
    "axial_bar": "elements",
    "bar_element_matrices": "elements",
    "journal_support": "elements",
    "law_domain": "elements",
    "point_mass": "elements",
    "rigid_disk": "elements",
    "spring": "elements",
    "tilt_spring": "elements",
    "timoshenko_beam": "elements",
    "AssembledSystem": "system",
}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())
