"""Adversarial trial of ``sweep --scheduler``: malformed local worker counts."""

from __future__ import annotations

import os

import pytest

from ggstab.errors import UsageError
from ggstab.sweep.distributed import parse_scheduler


def test_a_local_count_of_non_ascii_digits_is_a_usage_error() -> None:
    # '²'.isdigit() is True but int('²') raises ValueError: that was exit 70.
    with pytest.raises(UsageError, match="local:N"):
        parse_scheduler("local:²")


def test_a_local_count_far_above_the_cpus_is_refused_before_any_process_starts() -> None:
    # local:100000 started a hundred thousand worker processes on a 2-core machine and
    # hung; a typo must not fork-bomb the machine.
    cpus = len(os.sched_getaffinity(0))
    with pytest.raises(UsageError, match="at most"):
        parse_scheduler("local:100000")
    assert parse_scheduler(f"local:{4 * cpus}") == ("local", 4 * cpus)
    with pytest.raises(UsageError, match="at most"):
        parse_scheduler(f"local:{4 * cpus + 1}")
