"""The wire contract between processes: topics, message schemas and their codec.

Installed as ``reactive_gest.protocols``; the schemas arrive with the live service.
"""
