"""The test configuration itself: the deterministic hypothesis profile is active (no flaky runs)."""

import os

from hypothesis import settings


def test_hypothesis_profile_is_loaded():
    if os.environ.get("HYPOTHESIS_PROFILE", "ebf") == "ebf":
        assert settings().derandomize and settings().deadline is None
