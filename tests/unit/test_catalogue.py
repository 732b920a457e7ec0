"""The output catalogue (toolbox/catalogue.py): the writer refuses an undeclared dataset or
metric; docs/outputs.md is the catalogue's current text. (That every dataset a run writes is
declared with its unit and dimensions: tests/integration/test_catalogue_runs.py, it runs.)"""
from __future__ import annotations

import json
import pkgutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from bridgetrain import catalogue
from bridgetrain.hdf5io import write_results
from bridgetrain.result import Series

ROOT = Path(__file__).resolve().parents[2]


def test_docs_outputs_is_generated_from_the_catalogue():
    assert (ROOT / "docs" / "outputs.md").read_text() == catalogue.markdown(), \
        "regenerate: python -m bridgetrain.catalogue > docs/outputs.md"


def test_writer_refuses_undeclared_datasets_and_metrics(tmp_path):
    from bridgetrain.result import Result

    result = Result("r", "", 1.0)
    result.datasets["time"] = catalogue.series("time", np.arange(3.0))
    result.datasets["bridge/made_up"] = Series(np.zeros(3), "m")
    with pytest.raises(KeyError, match="catalogue"):
        write_results(tmp_path / "a.h5", [result], "")
    result.datasets.pop("bridge/made_up")
    result.summary["max_made_up"] = 1.0
    with pytest.raises(KeyError, match="catalogue"):
        write_results(tmp_path / "b.h5", [result], "")
    result.summary.pop("max_made_up")
    result.datasets["bridge/segments/x"] = Series(np.zeros(3), "mm")
    with pytest.raises(ValueError, match="catalogue says 'm'"):
        write_results(tmp_path / "c.h5", [result], "")


def test_pattern_lookup_prefers_the_most_specific_declaration():
    assert catalogue.lookup("train/connections/coupler_gap/force").owner == "GapElements"
    assert catalogue.lookup("train/connections/centre_plate_friction/force").unit == "N m"
    assert catalogue.lookup("train/connections/spring_set/force").dims == ("time", "element", "component")
    with pytest.raises(KeyError):
        catalogue.lookup("train/nothing")


def test_collecting_the_catalogue_imports_no_component_study_or_solver():
    # a fresh interpreter: what load_all() imports beyond `import bridgetrain.catalogue`
    code = textwrap.dedent("""
        import json, sys
        import bridgetrain.catalogue as catalogue
        before = set(sys.modules)
        catalogue.load_all()
        print(json.dumps({"all": sorted(sys.modules), "new": sorted(set(sys.modules) - before),
                          "outputs": len(catalogue.OUTPUTS), "metrics": len(catalogue.METRICS)}))
    """)
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    seen = json.loads(done.stdout)
    for prefix in ("bridgetrain.components", "bridgetrain.studies", "bridgetrain.system", "exudyn"):
        assert not [m for m in seen["all"] if m == prefix or m.startswith(prefix + ".")], prefix
    # what it imports: the declaration modules and the element families (plain data), nothing else
    assert all(m.startswith(("bridgetrain.declarations.", "bridgetrain.nonlinear.")) for m in seen["new"]), seen["new"]
    declaration_modules = {m for m in seen["all"] if m.startswith("bridgetrain.declarations.")}
    assert "bridgetrain.declarations.components.span" in declaration_modules
    assert "bridgetrain.declarations.studies.hslm" in declaration_modules
    assert seen["outputs"] > 200 and seen["metrics"] > 50     # the whole catalogue (252 and 58 today)


def test_every_declaration_module_is_collected():
    # a declaration module load_all() forgot would be missing from docs/outputs.md
    import bridgetrain.declarations as declarations

    catalogue.load_all()
    found = {m.name for m in pkgutil.walk_packages(declarations.__path__, "bridgetrain.declarations.")}
    assert found and not [m for m in found if m not in sys.modules], sorted(found - set(sys.modules))
