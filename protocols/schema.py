"""JSON Schema files for every message, generated from the msgspec types.

The files in ``protocols/schemas/`` are what a client in another language reads; a test
checks that they equal what this module generates. Regenerate them with
``python -m reactive_gest.protocols.schema DIR``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import msgspec
import numpy as np

from . import arrays
from .codec import MAX_MESSAGE_BYTES, AnyMessage
from .messages import PROTOCOL_VERSION

DRAFT = "https://json-schema.org/draft/2020-12/schema"


def _hook(tp: Any) -> dict[str, Any]:
    if getattr(tp, "__origin__", tp) is np.ndarray:
        return dict(arrays.ARRAY_SCHEMA)
    raise NotImplementedError(f"no schema for {tp}")


def message_types() -> list[Any]:
    """Every message Struct, in the order of the union."""
    return list(AnyMessage.__args__)  # type: ignore[attr-defined]


def tag(cls: Any) -> str:
    return str(cls.__struct_config__.tag)


def schemas() -> dict[str, dict[str, Any]]:
    """File name (without ``.json``) to schema, one per message type."""
    out: dict[str, dict[str, Any]] = {}
    for cls in message_types():
        (body,), components = msgspec.json.schema_components(
            [cls], schema_hook=_hook, ref_template="#/$defs/{name}"
        )
        root = components.pop(body["$ref"].rsplit("/", 1)[1])
        root["additionalProperties"] = False
        root["properties"]["v"] = {"const": PROTOCOL_VERSION, "default": PROTOCOL_VERSION}
        schema = {"$schema": DRAFT, "$id": f"reactive-gest/v{PROTOCOL_VERSION}/{tag(cls)}", **root}
        if components:
            schema["$defs"] = components
        schema["x-max-message-bytes"] = MAX_MESSAGE_BYTES
        out[tag(cls)] = schema
    return out


def render(schema: dict[str, Any]) -> str:
    return json.dumps(schema, indent=2, sort_keys=True) + "\n"


def write(folder: Path) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for name, schema in schemas().items():
        path = folder / f"{name}.json"
        path.write_text(render(schema), encoding="utf-8")
        written.append(path)
    return written


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: python -m reactive_gest.protocols.schema DIR", file=sys.stderr)
        sys.exit(2)
    for p in write(Path(sys.argv[1])):
        print(p)
