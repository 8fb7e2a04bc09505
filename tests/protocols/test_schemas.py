"""The JSON Schema files describe exactly what the codec sends and accepts."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import jsonschema
import msgspec
import pytest
from hypothesis import given, settings
from protocols_strategies import any_message

from reactive_gest.protocols import codec
from reactive_gest.protocols.schema import render, schemas, tag

SCHEMAS = Path(__file__).resolve().parents[2] / "protocols" / "schemas"


def load(name: str) -> dict[str, Any]:
    return msgspec.json.decode((SCHEMAS / f"{name}.json").read_bytes())


def test_the_schema_files_are_those_generated_from_the_message_types() -> None:
    generated = schemas()
    on_disk = {p.stem for p in SCHEMAS.glob("*.json")}
    assert on_disk == set(generated), "regenerate: python -m reactive_gest.protocols.schema DIR"
    for name, schema in generated.items():
        assert (SCHEMAS / f"{name}.json").read_text(encoding="utf-8") == render(schema), name


def test_every_schema_is_a_valid_draft_2020_12_schema() -> None:
    for path in sorted(SCHEMAS.glob("*.json")):
        jsonschema.Draft202012Validator.check_schema(load(path.stem))


@settings(max_examples=300, deadline=None)
@given(any_message())
def test_encoded_messages_validate_against_their_schema(msg: Any) -> None:
    header, _ = codec.encode(msg)
    jsonschema.validate(msgspec.msgpack.decode(header), load(tag(type(msg))))


@pytest.mark.parametrize(
    ("name", "instance"),
    [
        ("perform", {"type": "perform", "v": 1, "mode": "soon"}),
        ("perform", {"type": "perform", "v": 2}),
        ("status", {"type": "status", "v": 1, "extra": 1}),
        ("pose", {"type": "pose", "v": 1, "t": 0.0, "seq": 1, "q": {"dtype": "<f4", "shape": [1]}}),
        ("event", {"type": "event", "v": 1, "request_id": 1, "description_id": "x", "t": 0.0}),
    ],
)
def test_schemas_reject_what_the_codec_rejects(name: str, instance: dict[str, Any]) -> None:
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(instance, load(name))
    with pytest.raises(codec.ProtocolError):
        codec.decode(msgspec.msgpack.encode(instance), b"\0" * 8)


def test_protocol_md_names_every_message_type_and_the_limits() -> None:
    text = (SCHEMAS.parent / "PROTOCOL.md").read_text(encoding="utf-8")
    missing = [name for name in schemas() if f"`{name}`" not in text]
    assert not missing, f"PROTOCOL.md does not describe: {missing}"
    assert f"{codec.MAX_MESSAGE_BYTES:,}" in text
