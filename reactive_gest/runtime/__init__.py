"""The reactive runtime: clocks, the ZeroMQ bus, the module base and the engine.

Write a module by subclassing `Module`; assemble modules with `Engine` under a
`VirtualClock` (deterministic, as fast as possible) or a `RealTimeClock`; run a module
in its own process with `run_module_process`.
"""

from .address import AddressError, BrokerAddress
from .broker import Broker
from .bus import Endpoint, Incoming
from .clock import Clock, Lateness, RealTimeClock, Tick, VirtualClock
from .engine import Engine
from .errors import JoinFailed, ModuleFailed, RuntimeFailure, Stalled
from .module import UNTIL_MESSAGE, Module
from .process import run_module_process
from .tap import Tap

__all__ = [
    "UNTIL_MESSAGE",
    "AddressError",
    "Broker",
    "BrokerAddress",
    "Clock",
    "Endpoint",
    "Engine",
    "Incoming",
    "JoinFailed",
    "Lateness",
    "Module",
    "ModuleFailed",
    "RealTimeClock",
    "RuntimeFailure",
    "Stalled",
    "Tap",
    "Tick",
    "VirtualClock",
    "run_module_process",
]
