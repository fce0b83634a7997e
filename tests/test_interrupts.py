"""Ctrl-C and SIGTERM held while a sweep driver starts: recorded, raised on release, handlers
restored on exit."""

from __future__ import annotations

import os
import signal

import pytest

from gazesim.interrupts import HeldInterrupts


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_while_held_is_recorded_and_raised_on_release(sig):
    before = signal.getsignal(sig)
    with HeldInterrupts() as held:
        os.kill(os.getpid(), sig)  # delivered to the handler before the next bytecode
        assert held.pending == sig
        with pytest.raises(KeyboardInterrupt):
            held.release()
    assert signal.getsignal(sig) == before


def test_release_without_a_signal_raises_on_the_next_one():
    with HeldInterrupts() as held:
        held.release()
        assert held.pending is None
        with pytest.raises(KeyboardInterrupt):
            os.kill(os.getpid(), signal.SIGTERM)


def test_the_first_of_two_signals_is_the_one_recorded():
    with HeldInterrupts() as held:
        os.kill(os.getpid(), signal.SIGTERM)
        os.kill(os.getpid(), signal.SIGINT)
        assert held.pending == signal.SIGTERM
