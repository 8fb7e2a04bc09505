"""The arm feels the body with the hand (`control/guard.py`): the body's floats agree with
the avatar's solid body, the hand's points with its frames, and a hand that crossed the
head or the torso on its way between targets no longer does."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reactive_gest.avatar import load_avatar
from reactive_gest.avatar.body import HandSolid, hand_point_names, hand_surface
from reactive_gest.control import guard
from reactive_gest.verify.run import verify_files

AVATAR = load_avatar()
SOLID = AVATAR.body

_coordinate = st.floats(-0.5, 0.5, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(_coordinate, _coordinate, st.floats(0.8, 1.8)), min_size=1, max_size=8))
def test_the_depths_the_damper_reads_are_the_body_s(
    points: list[tuple[float, float, float]],
) -> None:
    p = np.array(points)
    depth, out, _ = SOLID.depth(p)
    assert np.allclose(SOLID.depths(p), depth, atol=1e-12)
    distance = SOLID.distance(p)
    for k in range(len(p)):  # the step's cheap test never claims a point further than it is
        assert SOLID.clear_of(p[k].tolist()) <= distance[k] + 1e-12
        assert np.allclose(SOLID.way_out(p[k].tolist()), out[k], atol=1e-12)


@pytest.mark.parametrize("side", ["left", "right"])
def test_the_hand_solid_is_the_hand_as_verify_measures_it(side: str) -> None:
    rng = np.random.default_rng(3)
    shape = HandSolid(AVATAR, side)  # type: ignore[arg-type]
    arm_idx, hand_idx = list(AVATAR.arm_indices(side)), list(AVATAR.hand_indices(side))  # type: ignore[arg-type]
    names = hand_point_names(side)  # type: ignore[arg-type]
    half = float(AVATAR.boxes[f"{side}_palm"][2]) / 2.0
    for _ in range(5):
        q = AVATAR.apply_mimic(rng.uniform(AVATAR.q_min, AVATAR.q_max)[None])
        rotations, positions = AVATAR.frame_poses(q)
        shape.angles = q[0, hand_idx].tolist()
        pose = AVATAR.arm(side).fk(q[0, arm_idx])  # type: ignore[arg-type]
        world = pose.position + shape.points() @ pose.rotation.T
        frames = positions[0, [AVATAR.frame_index(n) for n in names]]
        normal = rotations[0, AVATAR.frame_index(names[0])][:, 2]
        assert np.allclose(world, hand_surface(frames, normal, half), atol=1e-12)
        assert np.max(np.linalg.norm(shape.points(), axis=1)) <= shape.reach + 1e-9


def _gesture(name: str, shape: str, places: list[str]) -> str:
    moves = "\n".join(f"      pointing(point({p}))" for p in places)
    return f"""begin gesture {name}
  parbegin elementary-gesture right-arm
    begin seq-gestem
      configuration({shape})
    end seq-gestem
    begin seq-gestem
{moves}
    end seq-gestem
  parend elementary-gesture
end gesture
"""


#: Movements between places at the face whose joint-space lines carried a finger 0.85-0.9
#: cm into the head before the arm felt the body.
CROSSINGS = {
    "Sweep": ("spread", ["contact, forehead", "contact, chin", "contact, cheek, left"]),
    "Temple": ("angle", ["contact, temple, right", "contact, forehead", "contact, temple, left"]),
}


def _inside(tmp_path, name: str) -> float:  # type: ignore[no-untyped-def]
    shape, places = CROSSINGS[name]
    path = tmp_path / f"{name}.qsl"
    path.write_text(_gesture(name, shape, places))
    (result,) = verify_files([str(path)]).results
    (body,) = [c for c in result.checks if c.what == "body"]
    return body.measured


@pytest.mark.parametrize("name", sorted(CROSSINGS))
def test_a_hand_moving_across_the_face_stays_out_of_the_head(tmp_path, name: str) -> None:  # type: ignore[no-untyped-def]
    assert _inside(tmp_path, name) <= 0.5


def test_without_the_body_the_same_hand_goes_in(tmp_path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """The figures above are the guard's: an arm that does not feel the body carries the
    hand into the head on the same gestures."""
    import reactive_gest.control.limb as limb

    monkeypatch.setattr(limb, "guarded", lambda command, *rest: command)
    assert min(_inside(tmp_path, name) for name in CROSSINGS) > 0.5


def test_the_damper_adds_the_missing_normal_speed() -> None:
    """A command driving the deepest point into the body: after the damper, that point's
    speed along the body's normal (by finite differences of the arm's kinematics) is the
    approach the distance allows, within the damped solve's shortfall."""
    arm = AVATAR.arm("right")
    shape = HandSolid(AVATAR, "right")
    q = np.array([1.2, 0.1, 0.6, 2.2, 0.0, 0.0, 0.0])  # the hand before the face
    x, rotation, jp, jw = arm.kinematics_floats(q.tolist())
    levers = shape.points() @ np.array(rotation).T
    depths = SOLID.depths(levers + np.asarray(x))
    k = int(np.argmax(depths))
    normal = SOLID.depth(levers[k] + np.asarray(x))[1]
    into = -10.0 * np.asarray(
        [sum(normal[i] * jp[i][c] for i in range(3)) for c in range(4)]
    )  # joints 0-3 pushing the palm along -normal
    command = into.tolist()

    def point_at(angles: np.ndarray) -> np.ndarray:
        pose = arm.fk(angles)
        return pose.position + pose.rotation @ shape.points()[k]

    lower, upper = arm.lower[:4].tolist(), arm.upper[:4].tolist()
    out = guard.guarded(
        command, SOLID, shape, x, rotation, jp, jw, q[:4].tolist(), [0.0] * 4, lower, upper, 0.0
    )
    eps = 1e-6
    step = np.concatenate([np.asarray(out), np.zeros(3)])
    speed = float((point_at(q + eps * step) - point_at(q)) @ normal) / eps
    before = (
        float((point_at(q + eps * np.concatenate([into, np.zeros(3)])) - point_at(q)) @ normal)
        / eps
    )
    need = guard.GAIN * (float(depths[k]) - guard.PRESS)
    assert depths[k] > -guard.WATCH  # the case the damper is for
    assert before < need
    assert speed == pytest.approx(need, abs=0.05 * (need - before))
