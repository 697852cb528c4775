"""Two events of a visco-lock unit's time history: edge contact and hump onset.

* **Edge contact**: the first sample in hump mode, i.e. the inner plates have reached the
  stop (their leading edges touch the outer plates through the contact film) under a
  positive axial force, and a Coulomb torque adds to the viscous one
  (:func:`awdcli.visco.unit.update_mode`).  With eq. 5.58 as the whole axial force (the
  default) the plates drift to the stop within a few radians of slip, long before the fluid
  is hot (LSD II 3.2 s, VC 8.7 s into the thesis ramp).
* **Hump onset**: the thesis's hump, "a sudden and sharp increase in the transmitted torque"
  once, "at a certain critical temperature, ... the volume of silicone fluid has expanded to
  fully fill the voids" and the bulk pressure rises, so that "the plates come into direct
  contact" (lines 6616-6626).  Detected as the first sample at which both hold: the plates
  are in contact (hump mode) and the free expansion of the fluid fills the housing void
  (``free_void_fraction <= 0``, :func:`awdcli.visco.pressure.free_void_fraction`: the core
  at or above the void-filling temperature of eq. 5.69-5.71 with no gauge pressure, VC
  205.2 C, LSD II 220.5 C).  Contact before the filling is edge contact only; filled voids
  without contact are no hump.  Where the plates touch only after the voids fill (the
  centring lift option), both events fall on the same sample.

Both functions take the sampled channels and return the index of the first sample, or None.
"""

from __future__ import annotations

import numpy as np

from awdcli.visco.unit import MODE_HUMP


def _first(mask: np.ndarray) -> int | None:
    idx = np.flatnonzero(mask)
    return int(idx[0]) if idx.size else None


def _in_contact(mode) -> np.ndarray:
    return np.isclose(np.asarray(mode, dtype=float), float(MODE_HUMP))


def edge_contact_index(mode) -> int | None:
    """First sample in hump mode (plates at the stop), or None.

    Parameters
    ----------
    mode : array_like
        Mode channel (0 shear, 1 hump) [-].
    """
    return _first(_in_contact(mode))


def hump_onset_index(mode, free_void_fraction) -> int | None:
    """First sample in hump mode with the voids filled by the fluid's free expansion, or None.

    Parameters
    ----------
    mode : array_like
        Mode channel (0 shear, 1 hump) [-].
    free_void_fraction : array_like
        Housing void the uncompressed fluid leaves, over the housing void [-]
        (``free_void_fraction`` channel; <= 0 once the voids are filled).
    """
    fv = np.asarray(free_void_fraction, dtype=float)
    mode = np.asarray(mode, dtype=float)
    if fv.shape != mode.shape:
        raise ValueError(f"free_void_fraction: {fv.size} samples for {mode.size} mode samples")
    return _first(_in_contact(mode) & (fv <= 0.0))


__all__ = ["edge_contact_index", "hump_onset_index"]
