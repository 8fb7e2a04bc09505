"""The reactive runtime: clocks, the ZeroMQ bus, the module base and the engine."""
