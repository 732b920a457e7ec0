"""The report's input page in words (toolbox/report.py): the nonlinear switches as on/off and the
contact law by name (not Python's True/False), and every bearing line's own fixed point,
substructure stiffness and friction from ``[bridge] supports`` (models/supports.py), not one
bridge.pier_stiffness for all. The expected texts are written out from the configurations."""
from __future__ import annotations

import bridgetrain as bt
from bridgetrain.report import bearing_lines_text, nonlinear_text


def test_nonlinear_switches_in_words():
    nl = bt.Case.default().config["nonlinear"]
    assert nonlinear_text(nl) == ("friction elements on, clearances on; wheel-rail contact: S1002 wheels on UIC60 "
                                  "rails, inclined 1:40")
    off = bt.Case.from_dict({}).config["nonlinear"]
    text = nonlinear_text(off)
    assert text == "friction elements off, clearances off; wheel-rail contact: 1:20 cone (linear law)"
    assert "True" not in text and "False" not in text
    r65 = bt.Case.from_dict({"nonlinear": {"wheel_profile": "S1002", "rail_profile": "R65", "rail_inclination": "1:20",
                                           "clearances": True}}).config["nonlinear"]
    assert nonlinear_text(r65) == ("friction elements off, clearances on; wheel-rail contact: S1002 wheels on R65 "
                                   "rails, inclined 1:20")


def test_each_bearing_line_its_own_support():
    case = bt.Case.from_dict({"bridge": {"spans": [20.0, 20.0], "supports": [
        {"fixed": True, "stiffness": 1e9}, {"stiffness": 2e9, "friction": 0.05}, {"stiffness": 0.0}]},
        "nonlinear": {"friction": True, "bearing_friction": 0.03}})
    assert bearing_lines_text(case) == ("A fixed, substructure 1e+09 N/m; B sliding, substructure 2e+09 N/m, μ = 0.05; "
                                        "C sliding, substructure rigid, μ = 0.03")
    # simply supported girders in a row: the fixed point of girder 2 on line B, girder 1 slides there
    row = bt.Case.from_dict({"bridge": {"spans": [20.0, 20.0], "continuous": False, "pier_stiffness": 3e8,
                                        "supports": [{"fixed": True}, {"fixed": "start"}, {}]}})
    assert bearing_lines_text(row) == ("A fixed, substructure 3e+08 N/m; B girder 1 sliding, girder 2 fixed, "
                                       "substructure 3e+08 N/m; C sliding, substructure 3e+08 N/m")
    # no supports given: line A fixed, every line on bridge.pier_stiffness; no friction: no mu
    single = bt.Case.from_dict({"bridge": {"pier_stiffness": 5e9}})
    assert bearing_lines_text(single) == "A fixed, substructure 5e+09 N/m; B sliding, substructure 5e+09 N/m"
