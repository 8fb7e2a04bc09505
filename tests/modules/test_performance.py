"""The full runtime (RTC, SMS tasks, pose, recorder over real inproc sockets) performing
QSL under the virtual clock: timing through events, every target reached, determinism."""

from __future__ import annotations

import asyncio
from pathlib import Path

import numpy as np
import pytest
from perform_helpers import performed, prepared

from reactive_gest.modules.assembly import simulate
from reactive_gest.motion import Motion

ROOT = Path(__file__).parents[2]


def first(motion: Motion, kind: str, name: str) -> float:
    return next(e.t for e in motion.events if e.kind == kind and e.id == name)


def kinds(motion: Motion) -> list[str]:
    return [e.kind for e in motion.events]


TWO_ARMS = """
begin gesture G
  synchro2 at (0.5) sec from A B
  parbegin elementary-gesture B right-arm
    begin seq-gestem
      pointing(point(right-forward, medial))
    end seq-gestem
    begin seq-gestem
      configuration(fist)
    end seq-gestem
  parend elementary-gesture
  parbegin elementary-gesture A left-arm
    begin seq-gestem
      pointing(point(left-forward, medial))
    end seq-gestem
  parend elementary-gesture
  parbegin elementary-gesture C right-arm
    begin seq-gestem
      pointing(point(forward-up, proximal))
    end seq-gestem
  parend elementary-gesture
end gesture
"""


def test_synchro2_starts_a_half_second_after_its_reference_within_a_tick() -> None:
    m = performed(TWO_ARMS)
    assert first(m, "started", "A") - first(m, "started", "B") == pytest.approx(0.5, abs=0.01)


def test_elementary_gestures_of_one_arm_follow_each_other() -> None:
    m = performed(TWO_ARMS)
    assert first(m, "started", "C") == pytest.approx(first(m, "ended", "B"), abs=0.011)
    assert first(m, "ended", "G") >= max(first(m, "ended", "A"), first(m, "ended", "C"))


ABSOLUTE = """
begin phrase P
  synchro-abs after (1) sec Q
  Q
end phrase

begin gesture Q
  parbegin elementary-gesture L left-arm
    begin seq-gestem
      pointing(point(left-forward))
    end seq-gestem
  parend elementary-gesture
  parbegin elementary-gesture R right-arm
    begin seq-gestem
      pointing(point(right-forward))
    end seq-gestem
  parend elementary-gesture
end gesture
"""


def test_synchro_abs_starts_at_its_time_and_parallel_arms_start_together() -> None:
    m = performed(ABSOLUTE)
    assert first(m, "started", "Q") == pytest.approx(1.0, abs=0.01)
    assert first(m, "started", "L") == first(m, "started", "R") == first(m, "started", "Q")


def test_the_papers_phrase_reaches_every_target_and_returns_to_rest() -> None:
    m = performed((ROOT / "examples" / "thanks.qsl").read_text())
    assert "unreachable" not in kinds(m)
    signs = [e.id for e in m.events if e.kind == "started" and e.key and e.key.count("/") == 1]
    assert signs == ["Thank you", "You", "Listen to", "Me"]
    assert kinds(m)[-1] == "rest"
    assert np.all(m.q >= m.q_min - 1e-9) and np.all(m.q <= m.q_max + 1e-9)
    # the avatar starts and ends at rest: arms down (palms back where they hung, elbows
    # below the shoulders), hands relaxed
    names = list(m.point_names)
    for side in ("left", "right"):
        palm, elbow, shoulder = (names.index(f"{side}_{n}") for n in ("palm", "elbow", "shoulder"))
        assert np.linalg.norm(m.points[-1, palm] - m.points[0, palm]) < 0.03
        assert m.points[-1, elbow, 2] < m.points[-1, shoulder, 2] - 0.2
    arm = ("shoulder", "elbow", "forearm", "wrist")
    hands = [i for i, n in enumerate(m.joint_names) if not any(w in n for w in arm)]
    assert np.allclose(m.q[-1, hands], m.q[0, hands], atol=0.07)


def test_repeat_runs_a_description_the_given_number_of_times() -> None:
    m = performed((ROOT / "examples" / "crowd.qsl").read_text())
    starts = [e for e in m.events if e.kind == "started" and e.id == "config-crowd"]
    ends = [e for e in m.events if e.kind == "ended" and e.id == "config-crowd"]
    assert len(starts) == 1 and len(ends) == 1
    reached = [e for e in m.events if e.kind == "reached" and e.chain == "right-hand"]
    assert len(reached) >= 3 * 4  # four shapes, three times over (plus the return to rest)


def test_two_runs_of_the_same_input_give_identical_arrays() -> None:
    text = TWO_ARMS.replace("(0.5) sec", "(0.25) sec")
    a = performed(text)
    performed.cache_clear()
    b = performed(text)
    assert np.array_equal(a.t, b.t) and np.array_equal(a.q, b.q)
    assert a.events == b.events


@pytest.mark.parametrize(("text", "rate"), [(TWO_ARMS, 100.0), (ABSOLUTE, 37.0), (TWO_ARMS, 240.0)])
def test_the_fast_path_performs_exactly_what_the_general_barrier_performs(
    text: str, rate: float
) -> None:
    # the fast path leaves out the ticks of sleeping modules (the RTC until its next
    # timed trigger, chains at rest): the general barrier runs every one
    p = prepared(text)
    assert p.score is not None
    fast = asyncio.run(simulate(p.score, p.avatar, rate))
    general = asyncio.run(simulate(p.score, p.avatar, rate, fast_path=False))
    assert np.array_equal(fast.t, general.t) and np.array_equal(fast.q, general.q)
    assert fast.events == general.events


def test_the_motion_files_points_are_reproduced_from_q_by_an_independent_urdf_reader(
    tmp_path: Path,
) -> None:
    import yourdfpy

    from reactive_gest.cli import main

    m = performed(TWO_ARMS)
    urdf = tmp_path / "signer.urdf"
    assert main(["avatar", "--urdf", str(urdf)]) == 0
    robot = yourdfpy.URDF.load(str(urdf), build_scene_graph=True, load_meshes=False)
    names = list(m.joint_names)
    for k in range(0, len(m.t), max(len(m.t) // 6, 1)):
        robot.update_cfg({n: m.q[k, names.index(n)] for n in robot.actuated_joint_names})
        theirs = np.array([robot.get_transform(p, robot.base_link)[:3, 3] for p in m.point_names])
        assert np.max(np.abs(theirs - m.points[k])) < 1e-9


PROGRESS = """
begin gesture G
  synchro1 at (50) % from shape B
  parbegin elementary-gesture B right-arm
    begin seq-gestem
      pointing(point(right-forward-up, distal))
    end seq-gestem
  parend elementary-gesture
  parbegin elementary-gesture left-arm
    begin seq-gestem shape
      configuration(fist)
    end seq-gestem
  parend elementary-gesture
end gesture
"""


def test_synchro1_starts_when_its_reference_is_so_far_through_its_estimate() -> None:
    from perform_helpers import prepared

    m = performed(PROGRESS)
    score = prepared(PROGRESS).score
    assert score is not None
    (b,) = [p for p in score.parts if p.name == "B"]
    due = first(m, "started", "B") + 0.5 * b.estimate.duration
    assert first(m, "started", "shape") == pytest.approx(due, abs=0.011)


RATE = """
begin seq-gestem
  pointing(point(right-forward-up, distal))
  pointing(point(right, proximal))
end seq-gestem
"""


def test_the_rate_changes_the_sampling_not_the_motion() -> None:
    slow, fast = performed(RATE, 100.0), performed(RATE, 400.0)
    palm = list(slow.point_names).index("right_palm")
    reached = [
        [
            e.t
            for e in m.events
            if e.kind == "reached" and e.chain == "right-arm" and e.key != "rest"
        ]
        for m in (slow, fast)
    ]
    assert len(reached[0]) == len(reached[1]) == 2
    for a, b in zip(*reached, strict=True):
        assert abs(a - b) <= 0.05 * a + 0.02  # 5%, and two ticks of hand-over at 100 Hz
    for t in reached[0]:
        i, j = round(t * 100.0), round(t * 400.0)
        assert np.linalg.norm(slow.points[i, palm] - fast.points[j, palm]) < 0.005
