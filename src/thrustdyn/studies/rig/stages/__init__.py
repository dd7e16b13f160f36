"""The stages of the main job, one module each, computation only: ``compute(sim)`` (sim: the
RigSimulation) returns the stage's data object, with named fields (units in their names or
docstrings), ``datasets()`` (the NetCDF files, thrustdyn.studies.rig.points.DataFile) and
``summary()`` (the key numbers of the manifest). Its figures are drawn by
thrustdyn.plots.rig_stages, its report sections written by thrustdyn.studies.rig.sections,
both from that object; RigSimulation._stage writes them all."""

from thrustdyn.studies.rig.stages import (
    bearing_curves,
    chain,
    coupled,
    flow,
    frequency_response,
    lateral,
    limit_cycles,
    nonsmooth,
    pad_maps,
    stability,
    ssv,
    summary,
    transient,
    waterfalls,
)

__all__ = ["bearing_curves", "chain", "coupled", "flow", "frequency_response", "lateral", "limit_cycles",
           "nonsmooth", "pad_maps", "stability", "ssv", "summary",
           "transient", "waterfalls"]
