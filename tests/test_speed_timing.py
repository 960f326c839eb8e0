"""median_time: median, spread and result of repeated calls."""
import pytest

from nlsph.analysis import timing


def test_median_time_returns_median_spread_and_result(monkeypatch):
    ticks = iter([0.0, 1.0, 10.0, 13.0, 20.0, 22.0])     # durations 1, 3, 2
    monkeypatch.setattr(timing.time, "perf_counter", lambda: next(ticks))
    calls = []
    med, spread, res = timing.median_time(lambda: calls.append(1) or len(calls), repeats=3)
    assert (med, spread, res) == (2.0, 2.0, 3)


def test_median_time_even_repeats_and_validation():
    med, spread, res = timing.median_time(lambda: 7, repeats=2)
    assert res == 7 and med >= 0 and spread >= 0
    with pytest.raises(ValueError, match="repeats"):
        timing.median_time(lambda: 0, repeats=0)
