"""Shared avatar fixture: the default avatar, loaded once."""

from __future__ import annotations

import pytest

from reactive_gest.avatar import Avatar, load_avatar


@pytest.fixture(scope="session")
def avatar() -> Avatar:
    return load_avatar()
