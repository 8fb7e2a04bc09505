"""Semantic checks: what the grammar cannot see, each with its place and a fix."""

from __future__ import annotations

from qsl_helpers import load, messages, seq

EG_UP = (
    "parbegin elementary-gesture {head}\n"
    + seq("pointing(point(up))")
    + "parend elementary-gesture\n"
)


def gesture(name: str, head: str = "", rules: str = "", body: str = "") -> str:
    return f"begin gesture {name} {head}\n{rules}{body or EG_UP.format(head='')}end gesture\n"


def test_the_paper_examples_are_valid(examples_dir) -> None:  # type: ignore[no-untyped-def]
    from reactive_gest.qsl.loading import load_files

    loaded = load_files(sorted(examples_dir.glob("*.qsl")))
    assert [loaded.render(d) for d in loaded.diagnostics] == []


def test_unknown_reference_suggests_a_close_id() -> None:
    found = messages(gesture("Thank you"), "begin phrase P\n  Thank yuo right-arm\nend phrase\n")
    assert found == ["2:3: unknown gesture 'Thank yuo' [did you mean 'Thank you'?]"]


def test_reference_of_the_wrong_level() -> None:
    found = messages(seq("pointing(point(up))", header="S"), "begin phrase P\n  S\nend phrase\n")
    assert found == ["2:3: 'S' is a seq-gestem; a line here names a gesture"]


def test_duplicate_ids_across_files_name_both_places() -> None:
    loaded = load(gesture("G"), "\n" + gesture("G"))
    (dup,) = loaded.errors
    assert dup.span.source == "t1.qsl" and dup.span.start.line == 2
    assert dup.related[0][1].source == "t0.qsl"


def test_duplicate_ids_inside_one_description() -> None:
    body = EG_UP.format(head="Hand") + EG_UP.format(head="Hand")
    assert messages(gesture("G", body=body)) == ["7:1: duplicate id 'Hand' in this gesture"]


def test_a_seq_gestem_holds_one_kind_of_item() -> None:
    (msg,) = messages(seq("pointing(point(up))", "configuration(fist)"))
    assert msg.startswith("3:3: this seq-gestem holds movements; a configuration cannot follow")


def test_parallel_palm_and_metacarpus() -> None:
    assert messages(seq("orientation(up, down)"))[0].startswith(
        "2:3: palm 'up' and metacarpus 'down' are parallel"
    )
    assert messages(seq("orientation(up, forward-up)")) == []


def test_numbers_out_of_bounds() -> None:
    found = messages(
        gesture("A", rules="  repeat(0) H\n", body=EG_UP.format(head="H")),
        gesture("B", rules="  repeat(1000000000) H\n", body=EG_UP.format(head="H")),
        gesture(
            "C",
            rules="  synchro1 at (150) % from H K\n",
            body=EG_UP.format(head="H") + EG_UP.format(head="K"),
        ),
        gesture("D", rules="  synchro-abs after (-5) ms H\n", body=EG_UP.format(head="H")),
        seq("wave(point(right), point(up), point(left), 0)"),
        seq("zigzag(point(right), point(up), point(left), 2.5)"),
    )
    assert [m.split(": ", 1)[1] for m in found] == [
        "repeat takes a count from 1 to 100, not 0",
        "repeat takes a count from 1 to 100, not 1000000000",
        "synchro1 takes a percentage from 0 to 100, not 150",
        "a delay must be from 0 to 3600 sec, not -5 ms",
        "wave needs between 1 and 100 periods, not 0",
        "the count of zigzag must be a whole number, not 2.5",
    ]


def test_rules_name_parts_of_their_description() -> None:
    body = EG_UP.format(head="Hand")
    found = messages(
        gesture("Other", body=EG_UP.format(head="Far")),
        gesture("G", rules="  synchro2 at (1) sec from Hand Other\n", body=body),
    )
    assert found == [
        "2:3: 'Other' is not a part of this gesture [a rule names parts of the gesture it stands in]"
    ]


def test_rules_follow_references_and_may_be_ambiguous() -> None:
    lexicon = gesture("A") + gesture("B")
    ok = "begin phrase P\n  synchro1 at (50) % from B A\n  A\n  B\nend phrase\n"
    assert messages(lexicon, ok) == []
    twice = "begin phrase P\n  synchro1 at (50) % from B A\n  A\n  B\n  A\nend phrase\n"
    assert messages(lexicon, twice) == [
        "2:3: 'A' names 2 parts of this phrase [give the parts ids of their own]"
    ]


def test_rules_cannot_nest_or_loop() -> None:
    nested = gesture(
        "G",
        rules="  synchro2 at (1) sec from Hand Move\n",
        body="parbegin elementary-gesture Hand\n"
        + seq("pointing(point(up))", header="Move")
        + "parend elementary-gesture\n",
    )
    assert messages(nested) == ["2:3: a rule cannot synchronise a part with a part that holds it"]
    loop = gesture(
        "L",
        rules="  synchro2 at (1) sec from H K\n  synchro1 at (10) % from K H\n",
        body=EG_UP.format(head="H") + EG_UP.format(head="K"),
    )
    assert messages(loop) == ["2:3: these rules wait on each other: H -> K -> H"]


def test_a_start_is_set_once() -> None:
    twice = gesture(
        "T",
        rules="  synchro2 at (1) sec from H K\n  synchro-abs after (1) sec H\n",
        body=EG_UP.format(head="H") + EG_UP.format(head="K"),
    )
    assert messages(twice) == ["3:3: the start of 'H' is already set"]


def test_repeat_may_add_a_lexicon_seq_gestem_to_an_elementary_gesture() -> None:
    shape = seq("configuration(stretched, f-angle(index))", header="shape")
    eg = (
        "parbegin elementary-gesture E right-arm\n  repeat(3) shape\n"
        + seq("pointing(point(up))")
        + "parend elementary-gesture\n"
    )
    assert messages(shape, eg) == []
    assert messages(eg) == ["2:3: 'shape' is not a part of this elementary-gesture"]


def test_arms_of_an_elementary_gesture_agree() -> None:
    eg = (
        "parbegin elementary-gesture right-arm\n"
        + seq("pointing(point(up))", header="left-arm")
        + ("parend elementary-gesture\n")
    )
    assert messages(eg) == [
        "2:1: this seq-gestem is for left-arm, but its elementary gesture is for right-arm"
    ]


def test_an_empty_file_has_nothing_to_perform() -> None:
    assert messages("") == ["1:1: nothing to perform: the file holds no description"]
    assert messages("# only a comment\n\n") == [
        "1:1: nothing to perform: the file holds no description"
    ]


def test_an_unquoted_id_of_several_words_in_a_rule_gets_a_quoting_hint() -> None:
    lexicon = gesture("Wave back")
    phrase = "begin phrase P\n  repeat(2) Wave back\n  Wave back\nend phrase\n"
    found = messages(lexicon, phrase)
    assert (
        found[0]
        == "2:3: 'Wave' is not a part of this phrase [an id of several words is quoted in a rule: \"Wave back\"]"
    )
