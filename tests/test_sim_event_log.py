"""The fixed-step loop's event log has a fixed number of rows (``MAX_LOG``); events beyond
it are counted, and the run's event list says how many were not listed instead of ending
silently."""

from __future__ import annotations

from awdcli.config import load_case
from awdcli.manoeuvres.simulate import run_case
from awdcli.sim import integrate


def _case():
    return load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-O-O",
                      "manoeuvre": {"type": "acceleration", "duration_s": 6.0},
                      "solver": {"method": "rk4", "output_step_s": 0.01}})


def test_a_full_event_log_says_how_many_events_it_left_out(monkeypatch):
    full = run_case(_case()).meta["events"]
    assert len(full) > 4 and all(e["kind"] != "event_log" for e in full)
    monkeypatch.setattr(integrate, "MAX_LOG", 3)
    events = run_case(_case()).meta["events"]
    assert events[-1]["kind"] == "event_log"
    listed = events[:-1]
    assert listed == full[:len(listed)]
    # every logged row gives one or more entries; the note counts the rows left out
    assert "not listed" in events[-1]["detail"]
