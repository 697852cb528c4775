"""Layout codes (thesis ch. 4.4 and 6): every named code parses to the right structure."""

import itertools

import pytest

from awdcli.config import NAMED_LAYOUTS, LayoutConfig, load_case
from awdcli.errors import InputError


@pytest.fixture(autouse=True)
def _repository_library(monkeypatch):
    """These tests use the library shipped in the repository."""
    monkeypatch.delenv("AWDCLI_LIBRARY", raising=False)

MAP = {"O": "open", "L": "locked"}


@pytest.mark.parametrize("code", ["-".join(t) for t in itertools.product("OL", repeat=3)])
def test_open_locked_combinations(code):
    lay = LayoutConfig.model_validate(code)
    f, c, r = code.split("-")
    assert (lay.front.type, lay.centre.type, lay.rear.type) == (MAP[f], MAP[c], MAP[r])
    assert lay.drive == "awd" and lay.code == code
    assert lay.visco_positions() == []


@pytest.mark.parametrize(
    "code,centre", [("O-VC-O", "vc"), ("O-SS-O", "lsd_ss"), ("O-SC-O", "lsd_sc")]
)
def test_visco_centre(code, centre):
    lay = LayoutConfig.model_validate(code)
    assert lay.centre.type == centre
    assert (lay.front.type, lay.rear.type) == ("open", "open")
    assert lay.visco_positions() == ["centre"]


@pytest.mark.parametrize("code,drive", [("FWD", "fwd"), ("RWD", "rwd")])
def test_single_axle(code, drive):
    lay = LayoutConfig.model_validate(code)
    assert lay.drive == drive and lay.code == code.upper()


@pytest.mark.parametrize("code,split", [("O-O-O@30:70", 0.3), ("O-O-O@50:50", 0.5), ("L-O-O@25:75", 0.25)])
def test_planetary_split(code, split):
    lay = LayoutConfig.model_validate(code)
    assert lay.centre.type == "planetary"
    assert lay.centre.split_front == pytest.approx(split)


def test_axle_lsd_tokens():
    lay = LayoutConfig.model_validate("SS-L-SC")
    assert (lay.front.type, lay.centre.type, lay.rear.type) == ("lsd_ss", "locked", "lsd_sc")
    assert lay.visco_positions() == ["front", "rear"]


def test_every_named_layout_parses_and_keeps_its_code():
    assert len(NAMED_LAYOUTS) == 14
    for code in NAMED_LAYOUTS:
        assert LayoutConfig.model_validate(code).code == code


def test_structured_form_gets_a_code():
    lay = LayoutConfig.model_validate({"centre": {"type": "planetary", "split_front": 0.4}})
    assert lay.code == "O-O-O@40:60"
    lay = LayoutConfig.model_validate({"front": {"type": "locked"}, "centre": {"type": "lsd_sc", "device": "lsd2"}})
    assert lay.code == "L-SC-O" and lay.centre.device == "lsd2"


@pytest.mark.parametrize(
    "bad",
    ["O-X-O", "O-O", "", "O-L-O@30:70", "O-O-O@0:100", "AWD", "VC-O-O", "O-O-O@30"],
)
def test_bad_codes(bad):
    with pytest.raises(ValueError):
        LayoutConfig.model_validate(bad)


@pytest.mark.parametrize(
    "bad",
    [
        {"front": {"type": "planetary"}},
        {"centre": {"type": "open", "split_front": 0.3}},
        {"centre": {"type": "locked", "device": "vc"}},
        {"centre": {"type": "bogus"}},
        {"centre": {"type": "planetary", "split_front": 1.0}},
    ],
)
def test_bad_structures(bad):
    with pytest.raises(ValueError):
        LayoutConfig.model_validate(bad)


def test_code_follows_structure_after_override():
    case = load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-SS-O",
                      "overrides": {"layout.centre.type": "locked"}})
    assert case.layout.code == "O-L-O" and case.devices == {}
    assert LayoutConfig.model_validate("L-O-O@25:75").code == "L-O-O@25:75"


def test_bad_code_in_case_names_layout():
    with pytest.raises(InputError) as e:
        load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-Q-O"})
    assert e.value.field == "layout" and "O-Q-O" in e.value.problem


@pytest.mark.parametrize(
    "code,device,fluid",
    [("O-VC-O", "vc", "vc"), ("O-SS-O", "lsd1", "lsd1"), ("O-SC-O", "lsd1", "lsd1")],
)
def test_visco_devices_default_from_vehicle(code, device, fluid):
    case = load_case({"vehicle": "defender110", "soil": "clay", "layout": code})
    assert case.devices["centre"].name == device
    assert case.fluids["centre"].name == fluid
