"""Edge contact and hump onset detection (visco/onset.py): properties and bad input."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from awdcli.visco.onset import edge_contact_index, hump_onset_index


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.booleans(), st.floats(-0.2, 0.2)), min_size=1, max_size=40))
def test_hump_onset_is_contact_with_filled_voids_and_never_before_edge_contact(samples):
    mode = np.array([1.0 if c else 0.0 for c, _ in samples])
    void = np.array([v for _, v in samples])
    edge, hump = edge_contact_index(mode), hump_onset_index(mode, void)
    if edge is None:
        assert hump is None
    if hump is not None:
        assert edge is not None and hump >= edge
        assert mode[hump] == 1.0 and void[hump] <= 0.0
        assert not np.any((mode[:hump] == 1.0) & (void[:hump] <= 0.0))


def test_onset_needs_matching_channels():
    with pytest.raises(ValueError, match="free_void_fraction"):
        hump_onset_index([0, 1, 1], [0.1, 0.0])
    assert edge_contact_index([]) is None and hump_onset_index([], []) is None
