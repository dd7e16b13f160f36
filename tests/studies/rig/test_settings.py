"""The main job's settings: one name per concept across the [studies] tables, and former
names read as the new ones with a warning."""

import warnings

import pytest

from thrustdyn.case import load_case
from thrustdyn.errors import InputError, RenamedFieldWarning
from thrustdyn.studies.rig.settings import RENAMED_FIELDS, RigSettings, rig_settings


def _case(studies):
    return load_case("decamillo-rig").with_fields({"studies": studies})


@pytest.mark.parametrize(("table", "old", "new"),
                         [(t, o, n) for (t, o), n in RENAMED_FIELDS.items()])
def test_a_former_name_is_read_as_the_new_one_with_one_warning(table, old, new):
    values = [1.0, 2.0]
    with pytest.warns(RenamedFieldWarning, match=f"studies.{table}.{old}") as caught:
        settings = rig_settings(_case({table: {old: values}}))
    assert len(caught) == 1
    assert "\n" not in str(caught[0].message)
    assert list(getattr(getattr(settings, table), new)) == values


@pytest.mark.parametrize(("table", "old", "new"),
                         [(t, o, n) for (t, o), n in RENAMED_FIELDS.items()])
def test_both_names_in_one_table_is_an_input_error(table, old, new):
    with pytest.raises(InputError) as err, warnings.catch_warnings():
        warnings.simplefilter("ignore", RenamedFieldWarning)
        rig_settings(_case({table: {old: [1.0, 2.0], new: [1.0, 2.0]}}))
    assert err.value.field == f"studies.{table}.{old}"


def test_the_new_names_give_no_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error", RenamedFieldWarning)
        rig_settings(_case({"nonsmooth": {"load_kN": [1.0]},
                            "limit_cycles": {"flow_l_min": [1500.0]}}), quick=True)


def test_one_name_per_concept_across_the_tables():
    """A grid of a quantity has the quantity's name in every table (load_kN, flow_l_min, ...),
    never a plural in one table and the singular in another."""
    names = {}
    for table, info in RigSettings.model_fields.items():
        for field in info.annotation.model_fields:
            names.setdefault(field, set()).add(table)
    for field, tables in names.items():
        for other in names:
            if other != field and other.replace("s_", "_", 1) == field:
                pytest.fail(f"{other} ({sorted(names[other])}) and {field} ({sorted(tables)}) "
                            "name one concept twice")
    assert not set(RENAMED_FIELDS.values()) - set(names)
