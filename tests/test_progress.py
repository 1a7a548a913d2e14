"""Progress on a terminal and in a log (microswim.base.progress)."""

from __future__ import annotations

import io

from tqdm import tqdm

from microswim.base import progress
from microswim.base.progress import LogProgress, progress_bar


def test_a_log_gets_a_line_every_few_percent_and_one_at_the_end():
    out = io.StringIO()
    bar = progress_bar(total=1000, desc="runs", unit="run", file=out)
    assert isinstance(bar, LogProgress)
    for _ in range(1000):
        bar.update(1)
    bar.close()
    text = out.getvalue()
    lines = text.splitlines()
    assert "\r" not in text and text.endswith("\n")
    # the first update, then every 5 % (50 runs): 1, 50, 100, ..., 1000; the end's line repeats 1000
    expected = 1 + 1000 / (1000 * progress.LOG_EVERY_PERCENT / 100) + 1
    assert len(lines) == expected
    assert lines[-1].startswith("runs: 100%") and "1000/1000" in lines[-1]


def test_a_log_gets_a_line_every_few_seconds_when_the_size_is_unknown(monkeypatch):
    now = [0.0]
    monkeypatch.setattr(progress.time, "monotonic", lambda: now[0])
    out = io.StringIO()
    bar = progress_bar(desc="sims", file=out)
    for _ in range(100):  # 100 updates over 99 s: a line at 0, 30, 60, 90 s, and the end
        bar.update(1)
        now[0] += 1.0
    bar.close()
    assert len(out.getvalue().splitlines()) == 4 + 1


def test_a_terminal_gets_the_bar_and_disable_writes_nothing():
    assert type(progress_bar(total=3, file=io.StringIO(), interactive=True, disable=True)) is tqdm
    out = io.StringIO()
    bar = progress_bar(total=3, file=out, disable=True)
    bar.update(3)
    bar.close()
    assert out.getvalue() == ""
