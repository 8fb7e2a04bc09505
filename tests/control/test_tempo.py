"""The tempo: a global speed factor of the motion model. Fitts' law still holds, its slope
divided by the tempo, the speed profiles keep their bell, and the compiler's estimates
follow the loops."""

from __future__ import annotations

import asyncio

import numpy as np
import pytest

from reactive_gest.avatar import load_avatar
from reactive_gest.compiler.pipeline import prepare_loaded
from reactive_gest.control.errors import ControlError
from reactive_gest.control.params import ArmParams, LoopParams, at_tempo
from reactive_gest.laws.fitts import pointing
from reactive_gest.laws.measures import fitts_index
from reactive_gest.modules.assembly import simulate
from reactive_gest.qsl.loading import load_texts
from reactive_gest.qsl.sources import SourceText


def test_fitts_slope_is_divided_by_the_tempo_and_the_profiles_keep_their_bell() -> None:
    chain = load_avatar().arm("right")
    slopes = {}
    for tempo in (1.0, 2.0):
        params = ArmParams().at_tempo(tempo)
        done = [
            pointing(chain, d, w, (0.0, 0.0, 1.0), params=params)[0]
            for d in (0.1, 0.2, 0.3)
            for w in (0.005, 0.02)
        ]
        assert all(p.time is not None for p in done)
        bits = fitts_index(
            np.array([p.distance for p in done]), np.array([p.accuracy for p in done])
        )
        times = np.array([p.time for p in done], dtype=np.float64)
        assert np.corrcoef(bits, times)[0, 1] > 0.95  # still Fitts' law
        # still bell-shaped (the filter's bandwidth is not scaled: the shortest, fastest
        # movements at tempo 2 are smoothed a little, docs/motion-model.md)
        assert min(p.correlation for p in done) > 0.9
        slopes[tempo] = np.polyfit(bits, times, 1)[0]
    assert slopes[2.0] / slopes[1.0] == pytest.approx(0.5, abs=0.1)


def test_the_estimates_follow_the_loops_at_every_tempo() -> None:
    avatar = load_avatar()
    text = (
        "begin seq-gestem M right-arm\n  pointing(point(right-forward, medial))\nend seq-gestem\n"
    )
    for tempo in (0.5, 1.0, 1.5, 2.0):
        loaded = load_texts([SourceText("m.qsl", text)])
        prepared = prepare_loaded(loaded, ["m.qsl"], None, avatar, tempo)
        assert prepared.score is not None
        motion = asyncio.run(simulate(prepared.score, avatar, tempo=tempo))
        reached = next(e.t for e in motion.events if e.kind == "reached" and e.key != "rest")
        estimate = prepared.score.part(prepared.score.root).estimate.duration
        assert reached == pytest.approx(estimate, abs=0.04), tempo


def test_a_tempo_out_of_range_is_refused() -> None:
    with pytest.raises(ControlError, match="tempo"):
        at_tempo(LoopParams(), 10.0)
