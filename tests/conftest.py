"""Shared pytest configuration.

Hypothesis runs derandomized (the same examples on every run and machine), so the suite
is deterministic; set HYPOTHESIS_PROFILE to pick another registered profile.
"""

import os

from hypothesis import settings

settings.register_profile("ebf", derandomize=True, deadline=None, max_examples=60, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ebf"))
