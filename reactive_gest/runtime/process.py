"""A module in its own process, joining an engine through the broker's address.

``run_module_process(factory, "ipc:///tmp/x/bus")`` builds the module in this process,
connects it and runs it until the engine stops it (exit code 0), it fails (1), or
SIGTERM / SIGINT arrive (it then runs ``on_stop`` and leaves cleanly, exit code 0).
From a shell: ``python -m reactive_gest.runtime.process package.module:factory ADDRESS``.
"""

from __future__ import annotations

import asyncio
import contextlib
import importlib
import signal
import sys
from collections.abc import Callable

import zmq.asyncio

from .address import BrokerAddress, wants_ipv6
from .bus import Endpoint
from .errors import RuntimeFailure
from .module import Module
from .runner import ModuleRunner
from .security import SocketSecurity


def run_module_process(
    factory: Callable[[], Module],
    broker: str,
    *,
    join_timeout: float = 10.0,
    idle_timeout: float | None = None,
    security: SocketSecurity | None = None,
) -> int:
    """Run one module until it is stopped; the process exit code."""
    try:
        address = BrokerAddress.parse(broker)
        module = factory()
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    try:
        return asyncio.run(_serve(module, address, join_timeout, idle_timeout, security))
    except RuntimeFailure as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1


async def _serve(
    module: Module,
    address: BrokerAddress,
    join_timeout: float,
    idle_timeout: float | None,
    security: SocketSecurity | None = None,
) -> int:
    ctx = zmq.asyncio.Context()
    ctx.setsockopt(zmq.IPV6, wants_ipv6(str(address)))
    endpoint = Endpoint(ctx, address, module.name, security=security)
    runner = ModuleRunner(
        module, endpoint, where=str(address), join_timeout=join_timeout, idle_timeout=idle_timeout
    )
    task = asyncio.ensure_future(runner.run())
    loop = asyncio.get_running_loop()
    for sig in (signal.SIGTERM, signal.SIGINT):
        loop.add_signal_handler(sig, runner.request_stop)
    try:
        await task
    finally:
        for sig in (signal.SIGTERM, signal.SIGINT):
            with contextlib.suppress(Exception):
                loop.remove_signal_handler(sig)
        endpoint.close()
        ctx.term()
    return 0


def load_factory(spec: str) -> Callable[[], Module]:
    """``package.module:callable`` to the callable, with a clear error."""
    mod_name, _, attr = spec.partition(":")
    if not mod_name or not attr:
        raise ValueError(f"module factory {spec!r} is not of the form package.module:callable")
    try:
        factory = getattr(importlib.import_module(mod_name), attr)
    except (ImportError, AttributeError) as exc:
        raise ValueError(f"cannot load module factory {spec!r}: {exc}") from None
    if not callable(factory):
        raise ValueError(f"module factory {spec!r} is not callable")
    return factory  # type: ignore[no-any-return]


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 2:
        print(
            "usage: python -m reactive_gest.runtime.process package.module:factory ADDRESS",
            file=sys.stderr,
        )
        return 2
    try:
        factory = load_factory(args[0])
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return run_module_process(factory, args[1])


if __name__ == "__main__":
    sys.exit(main())
