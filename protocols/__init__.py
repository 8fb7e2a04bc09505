"""The wire contract between processes: topics, message schemas and their codec.

Installed as ``reactive_gest.protocols``: `topics` (names and the matching rule),
`messages` (the protocol's msgspec types), `control` (the runtime's own messages),
`codec` (frames to messages and back, validated), `schema` (the JSON Schema files in
``protocols/schemas/``). ``PROTOCOL.md`` describes it all for clients in any language.
"""
