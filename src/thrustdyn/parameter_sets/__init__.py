"""Named parameter sets from the literature: data only (values in the units of their names,
each set with its ``source``), no physics. ``thrustdyn.case`` builds the objects from them.

- bearings.py: pad sets of the DeCamillo rig (paper Table 3)
- lubricants.py: ISO VG32 / 46 / 68
- rig_rotor.py: the rig rotor (paper Table 2, assumptions A1-A6)
- rig_chain.py: the rig's axial chain (assumptions C1-C6)
- rig_supply.py: how the oil reaches the rig's pads (stated arrangement R1, assumptions R2-R5)
- table4.py: the paper's four studies (Table 4)
"""

from thrustdyn.parameter_sets.bearings import BEARINGS, bearing_parameters
from thrustdyn.parameter_sets.lubricants import LUBRICANTS, lubricant_key, lubricant_parameters
from thrustdyn.parameter_sets.rig_chain import CHAIN_PRESETS, HERTZ_PIVOT_EXAMPLE, RIG_CHAIN
from thrustdyn.parameter_sets.rig_rotor import RIG_ROTOR
from thrustdyn.parameter_sets.rig_supply import RIG_INLET_LAYER, RIG_LUBRICATION, RIG_SUPPLY_SOURCE
from thrustdyn.parameter_sets.table4 import RIG_BEARINGS, TABLE4, Table4Study, get_table4_study

__all__ = ["BEARINGS", "CHAIN_PRESETS", "HERTZ_PIVOT_EXAMPLE", "LUBRICANTS", "RIG_BEARINGS",
           "RIG_CHAIN", "RIG_INLET_LAYER", "RIG_LUBRICATION", "RIG_ROTOR", "RIG_SUPPLY_SOURCE", "TABLE4",
           "Table4Study", "bearing_parameters", "get_table4_study", "lubricant_key",
           "lubricant_parameters"]
