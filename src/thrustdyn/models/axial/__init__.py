"""Axial rotor models: the paper's one mass, and the chain with housings, supports and loader.

Modules: one_mass.py (OneMassAxialModel, a preset of the chain: one_mass_chain_preset),
chain_elements.py (Mass, FilmLink, SpringLink, LoaderLink and their validation), chain.py
(AxialChain: its elements in the one assembly, models/assembly.py, and its static
equilibrium), chain_load.py (the chain's time-varying static load); chains from case tables
are built by thrustdyn.case. Linear modes of any of them: thrustdyn.solvers.linear.
"""

from thrustdyn.models.axial.chain import AxialChain, ChainEquilibrium  # noqa: F401
from thrustdyn.models.axial.chain_elements import (  # noqa: F401
    GROUND, FilmLink, Link, LoaderLink, Mass, SpringLink, validate_chain,
)
from thrustdyn.models.axial.one_mass import (  # noqa: F401
    InstalledBearing, LinearisedAxial, OneMassAxialModel, one_mass_chain_preset,
)
