"""The front doors of the service's listening sockets, in a process of their own.

`frames` reads the frame headers of a ZMTP 3 stream and bounds whole messages; `server`
is the doors' process (``python -m reactive_gest.doors.server``): it takes listening
sockets from the engine's process and passes each connection's bytes on to a ZeroMQ
socket's private ipc path, closing a connection whose message passes its bound. The
engine's side is `reactive_gest.runtime.front_door`. This package imports nothing of
the rest, so the process starts in a fraction of the engine's time.
"""
