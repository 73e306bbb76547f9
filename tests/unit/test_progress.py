"""The progress line: what it shows, when it prints, and --log-file."""

import re

import softfoam_app.io.progress as progress
from softfoam_app import log
from softfoam_app.io.progress import Progress, _clock


def test_clock_format():
    assert _clock(5) == "0m05s" and _clock(125) == "2m05s" and _clock(3 * 3600 + 60) == "3h01m"


def test_plain_lines_every_interval_with_every_field(capsys, tmp_path, monkeypatch):

    now = [100.0]
    monkeypatch.setattr(progress.time, "perf_counter", lambda: now[0])
    log.set_file(str(tmp_path / "logs" / "run.log"))
    try:
        meter = Progress(levels=3, every=30.0, live=False)
        meter.start_level(1, 2.3, start=4.0, end=18.0, max_time=60.0, newton=10)
        now[0] = 110.0
        meter.step(t=6.0, dt=0.25, newton_total=14, tip=11.0)  # printed: the first
        now[0] = 120.0
        meter.step(t=7.0, dt=0.25, newton_total=17, tip=12.0)  # 10 s later: not printed
        now[0] = 141.0
        meter.step(t=9.0, dt=0.5, newton_total=19, tip=13.0, ruptures=4)
    finally:
        log.set_file(None)
    lines = [l for l in capsys.readouterr().err.splitlines() if "level" in l]
    assert len(lines) == 2
    first = lines[0]
    assert "level 2/3 (stretch 2.3)" in first and "t = 6/60" in first and "dt = 0.25" in first
    assert "4 Newton" in first and "tip x = 11" in first
    # Half of the crack's way done in 10 s: 10 s left in this level, then one level of 20 s.
    assert re.search(r"left about 0m30s", first)
    assert "4 ruptures" in lines[1] and "2 Newton" in lines[1]
    written = (tmp_path / "logs" / "run.log").read_text().splitlines()
    assert len(written) == 2 and "level 2/3" in written[0]


def test_quiet_prints_no_progress_but_still_logs(capsys, tmp_path):
    log.set_quiet(True)
    log.set_file(str(tmp_path / "run.log"))
    try:
        log.progress("level 1/1: t = 1")
        log.live("level 1/1: t = 2")
        log.warn("a warning")
    finally:
        log.set_quiet(False)
        log.set_file(None)
    err = capsys.readouterr().err
    assert "t = 1" not in err and "t = 2" not in err and "a warning" in err
    text = (tmp_path / "run.log").read_text()
    assert "t = 1" in text and "a warning" in text
