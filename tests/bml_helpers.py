"""Realizing BML in tests: one realizer of the shipped avatar and the co-speech lexicon,
speech timed by the speaking-rate model (deterministic wherever the tests run)."""

from __future__ import annotations

import asyncio
from functools import cache
from pathlib import Path

from reactive_gest.avatar import load_avatar
from reactive_gest.bml.lexicon import with_cospeech
from reactive_gest.bml.model import Block
from reactive_gest.bml.reader import parse_bml
from reactive_gest.bml.realize import Realized, Realizer
from reactive_gest.compiler.pipeline import planning_models
from reactive_gest.modules.bml_offline import Performed, perform_blocks, performer
from reactive_gest.qsl.loading import load_files

PARSER_TESTS = Path(__file__).parent / "bml" / "parser_tests"
BML = 'xmlns="http://www.bml-initiative.org/bml/bml-1.0"'


@cache
def realizer(synthesise: bool = False) -> Realizer:
    avatar = load_avatar(1.75, "right")
    lexicon = with_cospeech(load_files([], []))
    return Realizer(avatar, lexicon, planning_models(avatar), synthesise, performer(avatar))


def block(xml: str) -> Block:
    read = parse_bml(xml, "<test>")
    assert read.block is not None, read.warnings
    return read.block


def realize(xml: str) -> Realized:
    return realizer().realize(block(xml))


def perform(*blocks: tuple[float, str]) -> Performed:
    r = realizer()
    return asyncio.run(perform_blocks([(t, block(x)) for t, x in blocks], r, r.avatar))
