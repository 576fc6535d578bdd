"""What the command-line fuzz suites share (``test_cli_fuzz.py``, ``test_fuzz_commands.py``):
the stated exit codes, the example budget, a bound on time and the property itself.

``CLI_FUZZ_RANDOM=1`` draws fresh examples (with pytest's ``--hypothesis-seed``) and
``CLI_FUZZ_SCALE=N`` runs N times as many: the held-out sweep.
"""

from __future__ import annotations

import os
import signal
from collections.abc import Iterator
from contextlib import contextmanager

from hypothesis import HealthCheck, settings

#: 0 done, 1 the task failed, 2 bad input, 74 a file problem
STATED = {0, 1, 2, 74}
RANDOM = bool(os.environ.get("CLI_FUZZ_RANDOM"))
SCALE = int(os.environ.get("CLI_FUZZ_SCALE", "1"))


def fuzz(n: int) -> settings:
    """Hypothesis settings for ``n`` examples (times the scale), fixed unless RANDOM."""
    return settings(max_examples=n * SCALE, deadline=None, derandomize=not RANDOM,
                    suppress_health_check=[HealthCheck.function_scoped_fixture,
                                           HealthCheck.too_slow])


class Hang(Exception):
    pass


@contextmanager
def bounded(seconds: int) -> Iterator[None]:
    """Raise :class:`Hang` if the block takes longer than ``seconds``."""
    def alarm(signum, frame):
        raise Hang(f"no answer within {seconds} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def assert_stated(code: int, err: str, argv: list[str]) -> None:
    """A stated exit code, never a traceback or "internal error", and a word on failure."""
    assert code in STATED, (code, argv, err)
    assert "Traceback" not in err and "internal error" not in err, (argv, err)
    if code not in (0, 1):
        assert err.strip(), (argv, "failed without a word")
