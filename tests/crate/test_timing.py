"""Time allocation with arrival knots on the sample grid."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from lvla.crate.timing import allocate


@given(
    st.lists(st.floats(0.05, 5.0), min_size=2, max_size=12),
    st.floats(2.0, 20.0),
    st.data(),
)
def test_leg_ends_on_the_grid_and_durations_positive(weights, total, data):
    n = len(weights)
    ends = sorted(data.draw(st.sets(st.integers(0, n - 2), max_size=3))) + [n - 1]
    durations = allocate(np.array(weights), tuple(ends), total, 10.0, 30.0)
    knots = np.cumsum(durations)[ends]
    np.testing.assert_allclose(knots * 10, np.rint(knots * 10), atol=1e-9)
    assert (durations > 0).all() and (np.diff(knots) > 0).all()
    assert abs(durations.sum() - total) <= 0.05 * len(ends) + 0.1 * len(ends)


def test_total_never_exceeds_t_max():
    durations = allocate(np.ones(4), (3,), 30.04, 10.0, 30.0)
    assert durations.sum() <= 30.0 + 1e-12


def test_too_many_legs_for_t_max():
    with pytest.raises(ValueError, match="do not fit"):
        allocate(np.ones(4), (0, 1, 2, 3), 0.2, 10.0, 0.2)
