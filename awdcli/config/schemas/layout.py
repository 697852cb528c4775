"""Drivetrain layout: string codes as the thesis names them, or a structured form.

A code names the front, centre and rear units, ``FRONT-CENTRE-REAR``, each one of
``O`` (open differential), ``L`` (locked), ``VC`` (viscous coupling transmission: the centre
position then drives the rear axle directly and the front axle through the coupling),
``SS`` (viscous LSD, shaft-to-shaft) or ``SC`` (viscous LSD, shaft-to-carrier). A static
planetary split of the centre differential is written ``O-O-O@30:70`` (front:rear torque
shares). ``FWD`` and ``RWD`` drive one axle only, through its open differential.
"""

from __future__ import annotations

import re
from typing import Any, Literal, Optional

from pydantic import Field, model_validator

from awdcli.config.schemas.base import Model, OpenFraction

UnitType = Literal["open", "locked", "vc", "lsd_ss", "lsd_sc", "planetary"]
VISCO_TYPES = ("vc", "lsd_ss", "lsd_sc")
POSITIONS = ("front", "centre", "rear")

TOKENS = {"O": "open", "L": "locked", "VC": "vc", "SS": "lsd_ss", "SC": "lsd_sc"}
TOKEN_OF = {v: k for k, v in TOKENS.items()}
_CODE = re.compile(r"^(O|L|VC|SS|SC)-(O|L|VC|SS|SC)-(O|L|VC|SS|SC)(?:@(\d+(?:\.\d+)?):(\d+(?:\.\d+)?))?$")

#: The named layouts of the thesis, with a one-line description each.
NAMED_LAYOUTS: dict[str, str] = {
    **{
        f"{a}-{b}-{c}": "front {}, centre {}, rear {} differential".format(
            *("locked" if t == "L" else "open" for t in (a, b, c))
        )
        for a in "OL"
        for b in "OL"
        for c in "OL"
    },
    "O-VC-O": "viscous coupling transmission to the front axle, rear driven directly",
    "O-SS-O": "centre differential with a shaft-to-shaft viscous LSD",
    "O-SC-O": "centre differential with a shaft-to-carrier viscous LSD",
    "FWD": "front-wheel drive through the open front differential",
    "RWD": "rear-wheel drive through the open rear differential",
    "O-O-O@30:70": "planetary centre differential with a static 30:70 front:rear torque split",
}


class UnitConfig(Model):
    """One differential position."""

    type: UnitType = Field("open", description="open, locked, vc, lsd_ss, lsd_sc or planetary")
    split_front: OpenFraction = Field(
        0.5, description="front (or left) share of the input torque of a planetary/open unit [-]"
    )
    device: Optional[str] = Field(None, description="visco device (library name or path); default from the vehicle")
    fluid: Optional[str] = Field(None, description="fluid (library name or path); default from the vehicle")


class LayoutConfig(Model):
    """A drivetrain layout. Accepts a code string or the structured form."""

    code: str = Field("", description="canonical layout code, derived from the structure (a value given is replaced)")
    drive: Literal["awd", "fwd", "rwd"] = "awd"
    front: UnitConfig = UnitConfig()
    centre: UnitConfig = UnitConfig()
    rear: UnitConfig = UnitConfig()

    @model_validator(mode="before")
    @classmethod
    def _from_code(cls, data: Any) -> Any:
        if isinstance(data, str):
            return parse_layout_code(data)
        return data

    @model_validator(mode="after")
    def _checks(self) -> "LayoutConfig":
        for pos in ("front", "rear"):
            unit = getattr(self, pos)
            if unit.type == "planetary":
                raise ValueError(f"{pos}: a planetary split is only available at the centre")
            if unit.type == "vc":
                raise ValueError(f"{pos}: a viscous coupling transmission is only available at the centre")
        if self.centre.type != "planetary" and self.centre.split_front != 0.5:
            raise ValueError("centre.split_front other than 0.5 needs centre.type planetary")
        for pos in POSITIONS:
            unit = getattr(self, pos)
            if unit.type not in VISCO_TYPES and unit.type != "planetary" and (unit.device or unit.fluid):
                raise ValueError(f"{pos}: device/fluid given for a unit of type {unit.type}")
        self.code = layout_code(self)
        return self

    def visco_positions(self) -> list[str]:
        """Positions holding a visco device (type vc/lsd_ss/lsd_sc, or planetary with a device)."""
        out = []
        for pos in POSITIONS:
            unit = getattr(self, pos)
            if unit.type in VISCO_TYPES or (unit.type == "planetary" and unit.device):
                out.append(pos)
        return out


def parse_layout_code(code: str) -> dict[str, Any]:
    """Parse a layout code into the structured form (a dict).

    A code is written exactly in its canonical form (``O-L-O``, ``O-O-O@30:70``, ``FWD``): the
    code is what summaries, case ids and rating references match, so another spelling of a
    valid code (``o-l-o``, ``O-O-O@30.0:70.0``) is rejected with the canonical one named, and
    the shares of a static split add up to 100.

    Raises
    ------
    ValueError
        For a code that is not of the documented grammar or not in its canonical form.
    """
    written = str(code)
    text = written.strip().upper()
    if text in ("FWD", "RWD"):
        _check_canonical(written, text)
        return {"code": text, "drive": text.lower(), "front": {"type": "open"},
                "centre": {"type": "open"}, "rear": {"type": "open"}}
    m = _CODE.match(text)
    if not m:
        raise ValueError(
            f"unknown layout code {code!r}: use FRONT-CENTRE-REAR with O, L, VC, SS, SC "
            "(e.g. O-L-O, O-VC-O), an @FRONT:REAR split (O-O-O@30:70), FWD or RWD"
        )
    f, c, r, sf, sr = m.groups()
    canonical = f"{f}-{c}-{r}"
    out: dict[str, Any] = {"code": canonical, "drive": "awd", "front": {"type": TOKENS[f]},
                           "centre": {"type": TOKENS[c]}, "rear": {"type": TOKENS[r]}}
    if sf is not None:
        a, b = float(sf), float(sr)
        if c != "O":
            raise ValueError(f"layout code {code!r}: a static split needs an open centre (O)")
        if a <= 0 or b <= 0:
            raise ValueError(f"layout code {code!r}: split shares must be > 0")
        if abs(a + b - 100.0) > 1e-9:
            raise ValueError(f"layout code {code!r}: the split shares FRONT:REAR must add up to "
                             f"100, got {a:g} + {b:g} = {a + b:g}")
        canonical += f"@{a:g}:{b:g}"
        out["code"] = canonical
        out["centre"] = {"type": "planetary", "split_front": a / (a + b)}
    _check_canonical(written, canonical)
    return out


def _check_canonical(written: str, canonical: str) -> None:
    if written != canonical:
        raise ValueError(f"layout code {written!r} must be written as {canonical!r}")


def layout_code(layout: LayoutConfig) -> str:
    """The code of a structured layout when it has one, else a descriptive code."""
    if layout.drive != "awd":
        return layout.drive.upper()
    toks = []
    for pos in POSITIONS:
        unit = getattr(layout, pos)
        toks.append("O" if unit.type == "planetary" else TOKEN_OF[unit.type])
    code = "-".join(toks)
    if layout.centre.type == "planetary":
        f = layout.centre.split_front * 100.0
        code += f"@{f:g}:{100.0 - f:g}"
        if layout.centre.device:
            code += "+visco"
    return code
