"""Shared test settings and fixtures."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "default", deadline=None, max_examples=200,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "thorough", deadline=None, max_examples=600,
    suppress_health_check=[HealthCheck.too_slow],
)
# CI (CI=true, as .ci/run is run): the same examples every run, so that a red CI is
# reproducible and a green one is not luck; developers' runs keep drawing new examples
# (and hypothesis's database replays the failures they found).
settings.register_profile(
    "ci", deadline=None, max_examples=200, derandomize=True, database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get(
    "HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI", "").lower() in ("1", "true") else "default"))

REPO = Path(__file__).resolve().parents[1]


def shared_dir() -> Path | None:
    """The project's shared/ folder (benchmark data), if this checkout has one beside it."""
    env = os.environ.get("NAVLAB_SHARED")
    for cand in ([Path(env)] if env else []) + [REPO.parent / "shared", REPO / ".." / "shared"]:
        if (cand / "data" / "movingai").is_dir():
            return cand.resolve()
    return None


@pytest.fixture(scope="session")
def movingai_dir() -> Path:
    """shared/data/movingai, or skip with the reason."""
    d = shared_dir()
    if d is None:
        pytest.skip("MovingAI data not found: needs ../shared/data/movingai beside the repo "
                    "(or NAVLAB_SHARED=/path/to/shared)")
    return d / "data" / "movingai"
