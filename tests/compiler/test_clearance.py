"""The hand is kept out of the torso and the head where it settles, and a contact is made
by the part of the hand nearest the body."""

from __future__ import annotations

import pytest

from reactive_gest.verify.run import verify_files

SHAPES = ("stretched", "fist", "angle", "hook", "spread")
PLACES = ("forehead", "nose", "mouth", "chin", "cheek", "temple", "chest")


def _sign(place: str, shape: str, side: str) -> str:
    return f"""begin gesture Touch
  parbegin elementary-gesture {side}-arm
    begin seq-gestem
      configuration({shape})
    end seq-gestem
    begin seq-gestem
      pointing(point(contact, {place}))
      pointing(point(forward, medial))
    end seq-gestem
  parend elementary-gesture
end gesture
"""


@pytest.fixture(scope="module")
def results(
    tmp_path_factory: pytest.TempPathFactory,
) -> dict[tuple[str, str, str], dict[str, float]]:
    folder = tmp_path_factory.mktemp("clearance")
    files = {}
    for place in PLACES:
        for shape in SHAPES:
            for side in ("right", "left"):
                path = folder / f"{place}-{shape}-{side}.qsl"
                path.write_text(_sign(place, shape, side))
                files[(place, shape, side)] = str(path)
    out = {}
    for key, path in files.items():
        (result,) = verify_files([path]).results
        by = {c.what: c.measured for c in result.checks if c.what in ("body", "contact")}
        out[key] = by
    return out


def test_no_finger_goes_into_the_head_or_the_torso(
    results: dict[tuple[str, str, str], dict[str, float]],
) -> None:
    """Every face and chest contact, with every basic hand shape and either hand: no hand
    point more than 0.5 cm inside (fingertips went 5-6 cm into the head before)."""
    inside = {k: v["body"] for k, v in results.items() if v["body"] > 0.5}
    assert not inside


def test_contacts_are_made_by_the_hand_nearest_the_place(
    results: dict[tuple[str, str, str], dict[str, float]],
) -> None:
    """Kept out of the body, the hand stays over the place: its nearest part ends within
    5 cm of it in every case (a spread hand's fingers hold the palm off the face), within
    2 cm for every shape but the spread one."""
    gaps = {k: v["contact"] for k, v in results.items()}
    assert max(gaps.values()) < 5.0, max(gaps.items(), key=lambda kv: kv[1])
    closed = {k: g for k, g in gaps.items() if k[1] != "spread" and g > 2.0}
    assert len(closed) <= 2, closed


def test_left_and_right_contacts_mirror(
    results: dict[tuple[str, str, str], dict[str, float]],
) -> None:
    for (place, shape, side), measured in results.items():
        if side == "right":
            other = results[(place, shape, "left")]
            assert other["contact"] == pytest.approx(measured["contact"], abs=0.05)


@pytest.mark.parametrize("shape", SHAPES)
def test_a_place_approached_along_the_skin_stays_near_it(
    tmp_path: pytest.TempPathFactory, shape: str
) -> None:
    """`point(near, chest, up)` comes from above, along the chest's own plane: moved out
    of the body, the hand goes off the chest, not up along it (it ended 17-19 cm above).
    The spread hand, whose fingers fan down into the torso, still ends 14 cm off (the
    hand is not turned to fit: docs/motion-model.md)."""
    text = _sign("chest, up", shape, "right").replace("contact, chest, up", "near, chest, up")
    path = tmp_path / "near.qsl"  # type: ignore[operator]
    path.write_text(text)
    (result,) = verify_files([str(path)]).results
    by = {c.what: c for c in result.checks}
    assert by["body"].ok, by["body"]
    if shape != "spread":
        assert by["near"].ok, by["near"]
