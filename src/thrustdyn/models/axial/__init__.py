"""Axial rotor models: the paper's one mass, and the chain with housings, supports and loader."""

from thrustdyn.models.axial.chain import (  # noqa: F401
    GROUND, AxialChain, ChainEquilibrium, FilmLink, LoaderLink, Mass, SpringLink,
)
from thrustdyn.models.axial.chain_modes import ChainModes, chain_modes, linear_modes, receptance  # noqa: F401
from thrustdyn.models.axial.one_mass import (  # noqa: F401
    InstalledBearing, LinearisedAxial, OneMassAxialModel,
)
