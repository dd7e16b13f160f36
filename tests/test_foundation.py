"""Foundation: errors name field and value, case files validate, NetCDF round-trips."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
import xarray as xr

from thrustdyn.errors import ConvergenceError, InputError
from thrustdyn.case import load_case, parse_case
from thrustdyn.netcdf import load_dataset, save_dataset
from thrustdyn.units import celsius_to_kelvin, rpm_to_rad_s


def test_units():
    assert rpm_to_rad_s(60.0) == pytest.approx(2 * np.pi)
    assert celsius_to_kelvin(0.0) == 273.15


def test_input_error_names_field_and_value():
    err = InputError("clearance_um", -5.0, "must be > 0")
    assert "clearance_um" in str(err) and "-5.0" in str(err)
    assert isinstance(err, ValueError)


@given(field=st.text(max_size=12), reason=st.text(max_size=24))
def test_an_input_error_is_one_line_whatever_it_quotes(field, reason):
    """A reason quoting the user's text (pydantic's "Input tag '\\n' ...") stays on one line,
    and printable text is kept as it is."""
    message = str(InputError(field, "\n", reason))
    assert len(message.splitlines()) == 1
    if reason.isprintable():
        assert message.endswith(reason)


def test_convergence_error_carries_residual():
    err = ConvergenceError("Newton", 1e-3, 1e-10, 50)
    assert err.residual == 1e-3 and "1.000e-03" in str(err)


def test_builtin_case_loads():
    case = load_case("decamillo-rig")
    assert case.rotor.mass_kg == 213.0
    assert [b.parameter_set for b in case.bearings] == ["decamillo-1", "decamillo-2"]


def _rig_dict():
    import tomllib
    from importlib import resources

    return tomllib.loads(resources.files("thrustdyn.case").joinpath("builtin", "decamillo-rig.toml").read_text())


def test_malformed_case_names_field():
    data = _rig_dict()
    data["bearings"][0]["clearance_um"] = -260.0
    with pytest.raises(InputError, match=r"bearings\.0\.clearance_um"):
        parse_case(data)
    data = _rig_dict()
    data["rotor"]["mass_kilo"] = 1.0
    with pytest.raises(InputError, match="mass_kilo"):
        parse_case(data)


@pytest.mark.parametrize(
    "edit, field, value",
    [
        (lambda d: d.update(lubricant="VG1000"), "lubricant", "VG1000"),
        (lambda d: d["bearings"][1].update(parameter_set="nope"), "bearings.1.parameter_set", "nope"),
        (lambda d: d.update(pad_solver={"n_r": 2}), "pad_solver.n_r", "2"),
        (lambda d: d.update(pad_solver={"grid": 5}), "pad_solver.grid", "5"),
        (lambda d: d["operating"].update(speed_rpm="fast"), "operating.speed_rpm", "fast"),
    ],
)
def test_malformed_case_is_caught_when_read(edit, field, value):
    # names, pad-solver options and types are checked when the case is read, not at a solve
    data = _rig_dict()
    edit(data)
    with pytest.raises(InputError) as info:
        parse_case(data, "my.toml")
    message = str(info.value)
    assert message.startswith(f"my.toml: {field} = ") and value in message and "\n" not in message


def test_case_file_not_toml(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("name = [unclosed")
    with pytest.raises(InputError, match="not valid TOML"):
        load_case(bad)
    with pytest.raises(InputError, match="no such file"):
        load_case(tmp_path / "missing.toml")


def test_netcdf_roundtrip(tmp_path):
    ds = xr.Dataset(
        {"p": (("r", "theta"), np.arange(6.0).reshape(2, 3), {"units": "Pa"}),
         "stable": (("r",), np.array([True, False]))},
        coords={"r": ("r", [0.1, 0.2], {"units": "m"}), "theta": [0.0, 0.5, 1.0]},
        attrs={"isothermal": True, "inputs": {"speed_rpm": 14000.0}, "note": None},
    )
    path = save_dataset(ds, tmp_path / "a" / "x.nc")
    back = load_dataset(path)
    np.testing.assert_array_equal(back["p"].values, ds["p"].values)
    assert back["p"].attrs["units"] == "Pa"
    assert back["stable"].dtype == bool
    assert back.attrs["inputs"] == {"speed_rpm": 14000.0}
    assert back.attrs["isothermal"] == 1


def test_builtin_chain_case_loads():
    case = load_case("decamillo-rig-chain")
    assert case.chain is not None and case.chain.preset == "decamillo-rig"
    assert case.bearings == load_case("decamillo-rig").bearings


def test_every_subcommand_has_json_and_out():
    import typer

    from thrustdyn.cli.main import app

    commands = typer.main.get_command(app).commands
    assert {"run", "pad"} <= set(commands)
    for name, command in commands.items():
        opts = {o for param in command.params for o in param.opts}
        assert {"--json", "--out"} <= opts, name


def test_project_metadata_and_ci_run_the_readme_test_command():
    import re
    import tomllib
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    meta = tomllib.loads((root / "pyproject.toml").read_text())
    assert meta["project"]["requires-python"] == ">=3.11"
    for dep in meta["project"]["dependencies"]:
        assert ">=" in dep and "<" in dep.replace("<=", ""), f"unbounded dependency {dep}"
    assert "slow" in " ".join(meta["tool"]["pytest"]["ini_options"]["markers"])
    assert "not slow" in meta["tool"]["pytest"]["ini_options"]["addopts"]
    readme = (root / "README.md").read_text()
    ci = (root / ".ci" / "run").read_text()
    test_cmd = re.search(r"&& (\.venv/bin/python -m pytest[^\n`]*)", readme)
    assert test_cmd, "README has no test command"
    # CI runs exactly the README's test command, then (only) the README's documentation build
    docs_cmd = re.search(r"&& (\.venv/bin/sphinx-build -W[^\n`]*)", readme)
    assert docs_cmd, "README has no documentation build command"
    lines = [line for line in ci.rstrip().splitlines() if line.strip()]
    assert lines[-1].endswith(docs_cmd.group(1).strip()) and '".[docs]"' in lines[-1]
    assert lines[-2].endswith(test_cmd.group(1).strip())


def test_the_deferred_dask_probe_imports_dask_only_with_dask_arrays():
    """With the probe deferred (netcdf.defer_dask_probe), building Datasets (and asking whether
    a numpy array is a Dask array) does not import Dask; once dask.array is imported, xarray
    sees its arrays as Dask arrays (lazy)."""
    import subprocess
    import sys

    pytest.importorskip("dask.array")
    code = (
        "import sys, numpy as np, xarray as xr\n"
        "from thrustdyn.netcdf import defer_dask_probe\n"
        "assert defer_dask_probe()\n"
        "xr.Dataset({'p': (('r',), np.arange(3.0))}, coords={'r': [0.0, 1.0, 2.0]})\n"
        "assert 'dask' not in sys.modules, 'dask imported by a Dataset'\n"
        "from xarray.namedarray.utils import is_duck_dask_array\n"
        "assert not is_duck_dask_array(np.arange(3.0))\n"
        "assert 'dask' not in sys.modules, 'dask imported for a numpy array'\n"
        "import dask.array as da\n"
        "assert is_duck_dask_array(da.ones(4, chunks=2))\n"
        "v = xr.DataArray(da.ones(4, chunks=2), dims='x')\n"
        "assert isinstance(v.data, da.Array), type(v.data)\n"
        "assert float(v.sum()) == 4.0\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
