"""Test support: cheap arguments for every command of the CLI (coarse isothermal pads on the
small case, 5 collar positions, one worker), for tests that run every command (the fuzz of
tests/cli/test_properties.py, the design checks of tests/cli/test_every_command.py).

A command added to the application needs an entry in :func:`cheap_arguments` (a test fails
until it has one), so that those tests run it in seconds rather than on its defaults.
"""

from __future__ import annotations

from pathlib import Path

from support.small_case import SMALL_RIG_CASE


def write_inputs(root: Path) -> dict:
    """A coarser small case and a one-point grid study on it, in root.

    Returns
    -------
    dict
        ``case`` and ``study`` (file names) and ``root``.
    """
    case = root / "small.toml"
    case.write_text(SMALL_RIG_CASE.replace("n_r = 9, n_theta = 11", "n_r = 5, n_theta = 7"))
    study = root / "study.toml"
    study.write_text(f'case = "{case}"\noutputs = ["natural_frequency_Hz"]\n'
                     '[grid]\n"operating.static_load_kN" = [5.0]\n'
                     '[settings]\nn_positions = 5\n')
    return {"case": str(case), "study": str(study), "root": root}


def cheap_arguments(inputs: dict) -> dict[str, list[str]]:
    """The cheap arguments of each command (without ``--json`` or ``--strict``).

    Parameters
    ----------
    inputs : dict
        :func:`write_inputs`.

    Returns
    -------
    dict of str to list of str
        Command name -> arguments.
    """
    out = str(Path(inputs["root"]) / "out")
    grid = ["--isothermal", "--positions", "5", "--workers", "1"]
    case = ["--case", inputs["case"]]
    return {
        "run": case + ["--out", out, "--quick", "--stages", "pad_maps", "--workers", "1"],
        "pad": ["--load-kN", "10", "--isothermal", "--n-r", "5", "--n-theta", "7"],
        "pad-stability": ["--isothermal", "--n-r", "5", "--n-theta", "7"],
        "curves": grid + ["--clearance-um", "600"],
        "frf": case + grid,
        "transient": case + grid + ["--points-per-cycle", "8"],
        "modes": case + ["--positions", "5", "--workers", "1"],
        "campbell": ["--n-speeds", "2", "--workers", "1"],
        "waterfall": case + grid + ["--values", "5"],
        "report": ["--out", out],
        "study": [inputs["study"], "--out", out, "--workers", "1", "--no-figures"],
        "coupled": case + ["--positions", "5", "--workers", "1", "--linear-only"],
        "limit-cycle": ["--n-r", "5", "--n-theta", "7", "--vary", "load-kN:1:3", "--n-steps", "2",
                        "--harmonics", "2", "--max-points", "5"],
        "diagnose": case + ["--line-Hz", "140", "--load-kN", "5", "--positions", "5",
                            "--workers", "1"],
        "ssv": case + ["--vary", "operating.static_load_kN:5:5:1", "--vary",
                       "operating.speed_rpm:14000:14000:1", "--positions", "5", "--workers", "1",
                       "--out", out, "--no-pad-stability"],
    }
