"""A run leaves nothing behind: its Exudyn system is freed when the run ends. The pre-step
function Exudyn holds refers back to the project's System, a cycle through C++ that Python's
garbage collector cannot break; without System.close() every run's system and its stored sensor
histories stayed in memory (measured: +50 MB per 3-wagon run; a study worker at 7 GB after 21 R1
runs)."""
from __future__ import annotations

import gc
import weakref

import bridgetrain as bt
from bridgetrain import system as system_module


def test_the_system_of_a_finished_run_is_freed(monkeypatch):
    made = []
    init = system_module.System.__init__

    def tracked(self, *args, **kwargs):
        init(self, *args, **kwargs)
        made.append(weakref.ref(self))
    monkeypatch.setattr(system_module.System, "__init__", tracked)
    r = bt.run(bt.Case.from_dict({"train": {"kind": "freight", "wagons": 1}, "solver": {"end_time": 0.05}}))
    assert r.ok and r["bridge/midspan/displacement"].shape[0] > 1     # the outputs outlive the system
    gc.collect()
    assert made and all(ref() is None for ref in made), "a run's System is still alive"
