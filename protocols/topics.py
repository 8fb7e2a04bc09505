"""Topic names on the bus, and the one matching rule every subscriber applies.

ZeroMQ matches subscriptions by byte prefix, so ``state.arm`` would also receive
``state.arm2``. The bus therefore filters again: a subscription ``S`` matches topic ``T``
when ``T == S`` or ``T`` starts with ``S + "."``; the empty subscription matches all.
Topics are ASCII words joined by dots.
"""

from __future__ import annotations

import re

TARGET = "target"
STATE = "state"
EVENT = "event"
POSE = "pose"
SYSTEM = "system"
COMMAND = "command"
REPLY = "reply"

#: Topics under this prefix belong to the runtime itself (clock, barrier, joins).
CONTROL_PREFIX = "_rt"
CLOCK = "_rt.clock"
TICK_END = "_rt.tick-end"
JOIN = "_rt.join"

MAX_TOPIC_BYTES = 128
MAX_REMEMBERED = 4096
_valid: set[str] = set()
_TOPIC = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_\-]*(\.[A-Za-z0-9_][A-Za-z0-9_\-]*)*$")


class TopicError(ValueError):
    """A topic name that the bus cannot carry."""


def check_topic(topic: str) -> str:
    """Return ``topic`` if it is a valid name, else raise `TopicError` saying why.

    Names found valid are remembered (up to `MAX_REMEMBERED`): the modules build the same
    few topics every tick."""
    if topic in _valid:
        return topic
    if len(topic.encode()) > MAX_TOPIC_BYTES:
        raise TopicError(f"topic {topic[:40]!r}... is longer than {MAX_TOPIC_BYTES} bytes")
    if not _TOPIC.match(topic):
        raise TopicError(
            f"topic {topic!r} is not dot-separated words of letters, digits, '_' and '-'"
        )
    if len(_valid) < MAX_REMEMBERED:
        _valid.add(topic)
    return topic


def target(chain: str) -> str:
    """The topic on which a chain's targets arrive, e.g. ``target.right-arm``."""
    return check_topic(f"{TARGET}.{chain}")


def state(chain: str) -> str:
    """The topic on which a chain publishes its state, e.g. ``state.right-arm``."""
    return check_topic(f"{STATE}.{chain}")


def control(name: str) -> str:
    """The runtime's directed control topic for one module (welcome, stop)."""
    return check_topic(f"{CONTROL_PREFIX}.ctl.{name}")


def probe(name: str) -> str:
    """The topic a module publishes to itself to learn that its sockets are wired."""
    return check_topic(f"{CONTROL_PREFIX}.probe.{name}")


def matches(subscription: str, topic: str) -> bool:
    """Whether ``topic`` is ``subscription`` itself or one of its dotted children."""
    if not subscription:
        return True
    if not topic.startswith(subscription):
        return False
    return len(topic) == len(subscription) or topic[len(subscription)] == "."


def matches_any(subscriptions: tuple[str, ...], topic: str) -> bool:
    """Whether any of ``subscriptions`` matches ``topic``."""
    return any(matches(s, topic) for s in subscriptions)
