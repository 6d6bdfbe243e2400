"""Checks that the test machinery itself works; remove once real tests exist."""

import os

from hypothesis import given, settings, strategies as st


def test_hypothesis_profile_is_loaded():
    if os.environ.get("HYPOTHESIS_PROFILE", "ebf") == "ebf":
        assert settings().derandomize and settings().deadline is None


@given(st.integers(min_value=0, max_value=2**70))
def test_popcount_of_a_bitmask(mask):
    assert bin(mask).count("1") == sum((mask >> i) & 1 for i in range(mask.bit_length()))
