"""Footstep events a game cannot lose: every queue keeps each event until it is read.

The legs stage publishes a :class:`~gait_systems.pool.FootstepEvent` for every heel
strike and toe off, on whichever sub-step of whichever ``esper.process`` call it
happens. Each :class:`FootstepQueue` subscribed to a world receives every event
published after it subscribed and keeps it until :meth:`FootstepQueue.read`
returns it, so it does not matter how many simulation steps run between two reads
(a 60 Hz ``FixedStepClock`` drawn at 30, 20 or 7 frames per second loses nothing).
:func:`gait_systems.footstep_events` reads the world's default queue; a game with
several consumers (sounds, dust, a step counter) gives each its own queue
(:func:`gait_systems.footstep_queue`), so one reader cannot take another's events.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable

from gait_systems.pool import FootstepEvent

MAX_UNREAD = 100_000
"""Most events a queue holds unread (about 30 s of a 1,000-walker crowd); beyond it the oldest are
dropped and counted in :attr:`FootstepQueue.dropped`, so a queue nobody reads cannot grow without
bound."""


class FootstepQueue:
    """Footstep events of one world kept until read (see the module docstring).

    Attributes:
        dropped: events lost because more than ``max_unread`` waited unread (0 for a game that reads
            at least every few seconds).
        max_unread: the queue's capacity.
    """

    def __init__(self, hub: FootstepHub, max_unread: int = MAX_UNREAD) -> None:
        if isinstance(max_unread, bool) or not isinstance(max_unread, int) or max_unread < 1:
            raise ValueError(f"footstep_queue: max_unread must be an integer >= 1, got {max_unread!r}")
        self.max_unread = max_unread
        self.dropped = 0
        self._events: deque[FootstepEvent] = deque()
        self._hub: FootstepHub | None = hub

    def __len__(self) -> int:
        return len(self._events)

    def read(self) -> list[FootstepEvent]:
        """Every event received since the last read, oldest first (and forget them)."""
        events = list(self._events)
        self._events.clear()
        return events

    def close(self) -> None:
        """Stop receiving events (what is unread stays readable)."""
        if self._hub is not None:
            self._hub.unsubscribe(self)
            self._hub = None

    @property
    def closed(self) -> bool:
        """True once :meth:`close` was called."""
        return self._hub is None

    def _receive(self, events: Iterable[FootstepEvent]) -> None:
        self._events.extend(events)
        over = len(self._events) - self.max_unread
        if over > 0:
            for _ in range(over):
                self._events.popleft()
            self.dropped += over


class FootstepHub:
    """The queues subscribed to one world's footstep events, and its default queue."""

    def __init__(self) -> None:
        self._queues: list[FootstepQueue] = []
        self.default = self.subscribe()
        """The queue :func:`gait_systems.footstep_events` reads."""

    def subscribe(self, max_unread: int = MAX_UNREAD) -> FootstepQueue:
        """A new queue that receives every event published from now on."""
        queue = FootstepQueue(self, max_unread)
        self._queues.append(queue)
        return queue

    def unsubscribe(self, queue: FootstepQueue) -> None:
        """Stop delivering to ``queue``."""
        self._queues = [q for q in self._queues if q is not queue]

    def publish(self, events: list[FootstepEvent]) -> None:
        """Deliver ``events`` (in order) to every subscribed queue."""
        if events:
            for queue in self._queues:
                queue._receive(events)
