"""Voting buffer on the classifier's raw predictions (section 3.2.2.1.1).

Every ``hop`` = 10 raw predictions, the most frequent prediction among the last
``window`` = 20 is output (processed prediction, held until the next output).

Conventions (deterministic):
* the first output is produced once ``window`` raw predictions exist, then every ``hop``;
  before that the processed prediction is ``None``;
* ties are broken in favour of the tied label whose most recent occurrence is latest
  (the newer evidence wins).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Hashable, Iterable

__all__ = ["majority", "VotingBuffer", "vote"]


def majority(labels: list[Hashable]) -> Hashable:
    """Most frequent label; ties -> the tied label seen last in ``labels``."""
    if not labels:
        raise ValueError("majority: empty window")
    counts: dict[Hashable, int] = {}
    last: dict[Hashable, int] = {}
    for i, lab in enumerate(labels):
        counts[lab] = counts.get(lab, 0) + 1
        last[lab] = i
    best = max(counts.values())
    return max((lab for lab, c in counts.items() if c == best), key=last.__getitem__)


class VotingBuffer:
    """Online voting buffer: ``push(raw)`` returns the current processed prediction."""

    def __init__(self, window: int = 20, hop: int = 10) -> None:
        if window < 1 or hop < 1:
            raise ValueError(f"VotingBuffer: window ({window}) and hop ({hop}) must be >= 1")
        self.window = int(window)
        self.hop = int(hop)
        self.reset()

    def reset(self) -> None:
        """Forget all raw predictions; the output returns to None."""
        self._buf: deque[Hashable] = deque(maxlen=self.window)
        self._count = 0
        self.output: Hashable | None = None

    def push(self, raw: Hashable) -> Hashable | None:
        """Add one raw prediction; every ``hop`` samples (window full) update the output."""
        self._buf.append(raw)
        self._count += 1
        if self._count >= self.window and (self._count - self.window) % self.hop == 0:
            self.output = majority(list(self._buf))
        return self.output


def vote(stream: Iterable[Hashable], window: int = 20, hop: int = 10) -> list[Hashable | None]:
    """Processed prediction after each raw prediction of ``stream`` (same length)."""
    vb = VotingBuffer(window, hop)
    return [vb.push(r) for r in stream]
