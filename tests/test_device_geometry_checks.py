"""Device geometry checked at load time: plates in the housing, stack length, plate counts."""

from __future__ import annotations

import warnings

import pytest

from awdcli.config import load_device
from awdcli.errors import DataWarning, InputError


def test_library_vc_and_lsd1_are_consistent():
    for name in ("vc", "lsd1"):
        assert load_device(name).geometry_problems() == []


def test_lsd2_is_inconsistent_in_a2_and_warns_naming_its_notes():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        dev = load_device("lsd2")
    fields = [f for f, _ in dev.geometry_problems()]
    assert fields == ["housing.inner_diameter_m", "housing.length_m", "spacer.count"]
    msgs = [str(w.message) for w in caught if issubclass(w.category, DataWarning)]
    assert len(set(msgs)) == 1 and all(f in msgs[0] for f in fields)  # one line naming both
    # 2 x 39.8 mm plates in a 54.5 mm bore; 14 x 0.4 + 13 x 0.7 = 14.7 mm in 33 - 2 x 11 = 11 mm
    assert "0.0796" in msgs[0] and "14.700 mm" in msgs[0] and "11.000 mm" in msgs[0]
    assert "13 spacers for 13 inner plates" in msgs[0]
    assert all(any(f in note for note in dev.notes) for f in fields)


@pytest.mark.parametrize(
    "change,field",
    [
        ({"housing": {"inner_diameter_m": 0.11}}, "housing.inner_diameter_m"),
        ({"housing": {"length_m": 0.06}}, "housing.length_m"),
        ({"outer_plate": {"count": 27}}, "outer_plate.count"),
        ({"spacer": {"count": 27}}, "spacer.count"),
        ({"spacer": {"count": 25}}, "spacer.count"),
    ],
)
def test_inconsistent_user_geometry_is_an_input_error(change, field):
    with pytest.raises(InputError) as e:
        load_device({"base": "vc", **change})
    assert field in str(e.value)


def test_a_note_naming_the_field_turns_the_error_into_a_warning():
    with pytest.warns(DataWarning, match="outer_plate.count"):
        dev = load_device({"base": "vc", "outer_plate": {"count": 27},
                           "notes": ["outer_plate.count: one plate fewer, as measured"]})
    assert dev.outer_plate.count == 27
