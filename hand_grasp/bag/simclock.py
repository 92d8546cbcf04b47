"""Simulated time at a reception instant, from the /clock messages received so far (no ROS import).

A recorder with --use-sim-time stamps each message with the simulated time at which it arrived, as
rclpy's sim-time clock would have read then. Taking messages in batches after a stall must not
stamp them all with the newest /clock: the lookup is by the DDS reception timestamps of both.
"""
from __future__ import annotations

from bisect import bisect_right
from collections import deque


class SimClock:
    """The last ``keep`` /clock readings, by reception time (ns of the system clock)."""

    def __init__(self, keep: int = 4096) -> None:
        self._recv: deque[int] = deque(maxlen=keep)
        self._clock: deque[int] = deque(maxlen=keep)
        self._count = 0

    def update(self, received_ns: int, clock_ns: int) -> None:
        """A /clock message with value ``clock_ns`` received at ``received_ns`` (0: unknown, now)."""
        if self._recv and received_ns < self._recv[-1]:
            received_ns = self._recv[-1]        # keep the history sorted (unknown or reordered stamps)
        self._recv.append(received_ns)
        self._clock.append(clock_ns)
        self._count += 1

    def at(self, received_ns: int) -> int:
        """Simulated time (ns) when a message received at ``received_ns`` arrived: the value of the
        last /clock received no later than it; 0 before the first (as rclpy's sim time); the latest
        when the reception time is unknown (0)."""
        if not self._recv:
            return 0
        if received_ns <= 0 or received_ns >= self._recv[-1]:
            return self._clock[-1]
        i = bisect_right(self._recv, received_ns)
        if i:
            return self._clock[i - 1]
        return self._clock[0] if self._count > len(self._clock) else 0     # older than what is kept
