"""External tools for the slow flows: skip where one is missing, fail under CI."""

import os

import pytest

__all__ = ["require", "IN_CI"]

#: CI runs with CI=true (.ci/run exports it): there a missing tool is a failure.
IN_CI = os.environ.get("CI", "").lower() == "true"


def require(path, what):
    """``path`` (a tool found on PATH, or None): skip the test where it is None, or fail it
    under CI."""
    if path is None:
        message = f"{what} is not installed"
        if IN_CI:
            pytest.fail(f"{message}, and CI must run every tool flow (.ci/run installs it)")
        pytest.skip(message)
    return path
