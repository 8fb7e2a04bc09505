"""The engine: a broker, a clock and modules, assembled in one process.

The embedded default needs nothing started by hand: the broker listens on a private
inproc address and every local module runs as a task of one task group. Give a broker
address (ipc:// or tcp://) and ``remote`` names, and modules in other processes
(`run_module_process`) join the same bus and, under the virtual clock, the same barrier;
the local modules still meet on the private inproc address.
"""

from __future__ import annotations

import asyncio
import uuid
from collections.abc import Callable, Sequence
from types import TracebackType
from typing import Any

import zmq
import zmq.asyncio

from .address import BrokerAddress, wants_ipv6
from .admission import Admission
from .broker import DEFAULT_HWM, Broker
from .bus import Endpoint
from .clock import Clock
from .coordinator import ENGINE, Coordinator
from .driver import LocalDriver
from .errors import ModuleFailed, RuntimeFailure
from .loop_broker import LoopBroker
from .module import Module
from .runner import ModuleRunner
from .security import SocketSecurity
from .tap import Tap


class Engine:
    """``async with Engine(modules, clock) as engine: await engine.run(ticks)``."""

    def __init__(
        self,
        modules: Sequence[Module],
        clock: Clock,
        *,
        broker: str | None = None,
        remote: Sequence[str] = (),
        stall_timeout: float = 10.0,
        join_timeout: float = 10.0,
        liveness: float = 2.0,
        hwm: int = DEFAULT_HWM,
        security: SocketSecurity | None = None,
        broker_on_loop: bool | None = None,
        fast_path: bool = True,
    ) -> None:
        names = [m.name for m in modules] + list(remote)
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise ValueError(f"module names must be unique: {', '.join(duplicates)}")
        self.modules, self.clock = list(modules), clock
        # with no module of its own (the `broker` command) the engine gains nothing from a
        # broker on its loop, and a broker thread keeps forwarding off the engine's loop
        self._on_loop = bool(modules) if broker_on_loop is None else broker_on_loop
        self._base = broker or f"inproc://bus-{uuid.uuid4().hex}"
        self._members = set(names)
        # under the virtual clock the barrier's fast path needs every member local; under
        # the real clock the local ones are driven and the others tick on their own
        self._fast = fast_path and (not remote or clock.kind == "real")
        self._stall, self._join, self._hwm = stall_timeout, join_timeout, hwm
        self._liveness = liveness
        self._security = security
        self._ctx: zmq.asyncio.Context | None = None
        self._broker: Broker | LoopBroker | None = None
        self._endpoints: list[Endpoint] = []
        self._tg: asyncio.TaskGroup | None = None
        self._coordinator: Coordinator | None = None
        self.runners: list[ModuleRunner] = []
        self._taps = 0

    @property
    def address(self) -> BrokerAddress:
        """Where the broker listens (after entering), for modules in other processes."""
        if self._broker is None:
            raise RuntimeError("the engine has not started")
        return self._broker.address

    @property
    def coordinator(self) -> Coordinator:
        if self._coordinator is None:
            raise RuntimeError("the engine has not started")
        return self._coordinator

    @property
    def tick(self) -> int:
        """The index of the next tick to run."""
        return self.coordinator.next_index

    async def __aenter__(self) -> Engine:
        self._ctx = zmq.asyncio.Context()
        # only for IPv6 addresses: with it on, libzmq names an IPv4 bind ::ffff:127.0.0.1
        self._ctx.setsockopt(zmq.IPV6, wants_ipv6(self._base))
        try:
            self._broker = self._make_broker(self._ctx)
            where = str(self._broker.address)
            self._coordinator = Coordinator(
                self._endpoint(ENGINE),
                self.clock,
                self._members,
                where=where,
                stall_timeout=self._stall,
            )
            await self._coordinator.wire(self._join)
            self._tg = asyncio.TaskGroup()
            await self._tg.__aenter__()
        except BaseException:
            self._close()
            raise
        try:
            for module in self.modules:
                runner = ModuleRunner(
                    module, self._endpoint(module.name), where=where, join_timeout=self._join
                )
                self.runners.append(runner)
                self._tg.create_task(runner.run(), name=f"module {module.name}")
            on_loop = isinstance(self._broker, LoopBroker)
            if self._fast and self.runners and (on_loop or self.clock.kind == "real"):
                self._coordinator.driver = LocalDriver(
                    self.runners,
                    self._broker if isinstance(self._broker, LoopBroker) else None,
                    virtual=self.clock.kind == "virtual",
                )
            await self._coordinator.gather(self._join)
            await self._coordinator.start()
        except BaseException as exc:
            await self.__aexit__(type(exc), exc, exc.__traceback__)
            raise
        return self

    async def run(self, ticks: int, until: Callable[[], bool] | None = None) -> int:
        """Run ``ticks`` more ticks, or stop after the first after which ``until()`` is
        true (checked after each tick); the ticks run."""
        if ticks < 0:
            raise ValueError(f"cannot run {ticks} ticks")
        return await self.coordinator.run(ticks, until)

    def stop_soon(self) -> None:
        """Make `run` return after the tick under way, and every later `run` at once
        (from a signal handler, say); leaving the ``async with`` then stops the modules."""
        self.coordinator.stop_requested = True

    async def run_for(self, seconds: float) -> None:
        """Run for ``seconds`` of engine time (rounded to whole ticks)."""
        await self.run(round(seconds * self.clock.rate_hz))

    def tap(self, *subscriptions: str) -> Tap:
        """Watch ``subscriptions`` from the embedding program: ``async with engine.tap(...)``."""
        self._taps += 1
        return Tap(self._endpoint(f"tap-{self._taps}"), subscriptions, str(self.address))

    def publish(self, topic: str, message: Any) -> bool:
        """Publish from the engine itself (e.g. a command from the embedding program)."""
        return self.coordinator.ep.publish(topic, message)

    async def __aexit__(
        self, et: type[BaseException] | None, ev: BaseException | None, tb: TracebackType | None
    ) -> None:
        try:
            if self._coordinator is not None:
                await self._shutdown(et is None)
            if self._tg is not None:
                tg, self._tg = self._tg, None
                await tg.__aexit__(et, ev, tb)
        except BaseExceptionGroup as group:
            raise _first_failure(group) from None
        finally:
            self._close()

    async def _shutdown(self, graceful: bool) -> None:
        try:
            await self.coordinator.stop(timeout=5.0 if graceful else 0.05)
        except RuntimeFailure:
            if graceful:
                raise

    def _make_broker(self, ctx: zmq.asyncio.Context) -> Broker | LoopBroker:
        """On the engine's loop (the local modules then meet on a private inproc address,
        other processes at ``broker``), unless ``broker_on_loop`` is False (the default
        without local modules) or CURVE is on: then `Broker`, in a thread of its own (where
        CURVE applies to every connection)."""
        address = BrokerAddress.parse(self._base)
        if self._on_loop and self._security is None:
            local = None
            if not self._base.startswith("inproc://"):
                local = BrokerAddress.parse(f"inproc://bus-{uuid.uuid4().hex}")
            admit = Admission(self._local_names(), lambda: self.coordinator.members)
            return LoopBroker(ctx, address, hwm=self._hwm, local=local, admit=admit)
        sync_ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context.shadow(ctx.underlying)
        return Broker(sync_ctx, address, hwm=self._hwm, security=self._security)

    def _local_names(self) -> set[str]:
        """Who speaks from inside this process: the modules, the coordinator, the taps."""
        return {ENGINE, *(m.name for m in self.modules)}

    def _endpoint(self, name: str) -> Endpoint:
        assert self._ctx is not None and self._broker is not None
        if isinstance(self._broker, LoopBroker):
            b = self._broker
            ep = Endpoint(self._ctx, b.local, name, hwm=self._hwm, publisher=b.publisher)
        else:
            a = self._broker.address
            ep = Endpoint(self._ctx, a, name, hwm=self._hwm, security=self._security)
        self._endpoints.append(ep)
        return ep

    def _close(self) -> None:
        for ep in self._endpoints:
            ep.close()
        self._endpoints.clear()
        if self._broker is not None:
            self._broker.stop()
            self._broker = None
        if self._security is not None:
            self._security.close()
        if self._ctx is not None:
            self._ctx.term()
            self._ctx = None


def _first_failure(group: BaseExceptionGroup[BaseException]) -> BaseException:
    """The most telling error of a task group: a module's failure if there is one."""
    failures = group.subgroup(ModuleFailed)
    if failures is not None:
        return _leaf(failures)
    runtime = group.subgroup(RuntimeFailure)
    return _leaf(runtime if runtime is not None else group)


def _leaf(group: BaseExceptionGroup[Any]) -> BaseException:
    first: BaseException = group.exceptions[0]
    return _leaf(first) if isinstance(first, BaseExceptionGroup) else first
