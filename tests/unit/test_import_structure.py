"""The import structure (issue 28, item 5): no import cycle among the modules at module level, no
module-level import against the layering studies -> toolbox -> models -> nonlinear -> base.

The graph is built from the source with ``ast`` by ``.ci/import_cycles.py`` (stdlib only, no
import of the package); CI also runs that script, which prints the whole report. Skipped where
the source tree is absent (the wheel check runs the tests against the installed wheel).
"""
from __future__ import annotations

import importlib.util
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / ".ci" / "import_cycles.py"

pytestmark = pytest.mark.skipif(not (SCRIPT.is_file() and (ROOT / "toolbox").is_dir()),
                                reason="needs the source tree (.ci/import_cycles.py, toolbox/)")


@pytest.fixture(scope="module")
def graph():
    spec = importlib.util.spec_from_file_location("import_cycles", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module      # its dataclasses look their module up
    spec.loader.exec_module(module)
    yield module
    sys.modules.pop(spec.name, None)


def test_no_module_level_cycle_and_no_upward_import(graph):
    text, ok = graph.report(ROOT)
    assert ok, text


def test_every_package_folder_is_scanned(graph):
    modules = graph.modules(ROOT)
    for name in ("bridgetrain", "bridgetrain.components.span", "bridgetrain.models.vehicle",
                 "bridgetrain.nonlinear.families", "bridgetrain.studies.registry"):
        assert name in modules
    edges = graph.import_edges(ROOT)
    assert any(e.source == "bridgetrain.models.wagon" and e.target == "bridgetrain.nonlinear.families"
               and not e.deferred for e in edges)


def _tree(tmp_path: Path, files: dict[str, str]) -> Path:
    (tmp_path / "setup.cfg").write_text("[options]\npackage_dir =\n    bridgetrain = toolbox\n"
                                        "    bridgetrain.models = models\n")
    for rel, text in files.items():
        path = tmp_path / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text))
    return tmp_path


def test_a_module_level_cycle_fails_a_deferred_or_type_checking_one_does_not(graph, tmp_path):
    root = _tree(tmp_path, {
        "toolbox/__init__.py": "",
        "toolbox/a.py": "from bridgetrain import b\n",
        "toolbox/b.py": "def f():\n    from bridgetrain.a import x\n",
        "toolbox/c.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from bridgetrain.a import x\n",
        "models/__init__.py": "",
    })
    text, ok = graph.report(root)
    assert ok, text
    assert "cycles counting deferred imports too: 1" in text
    assert not any(e.source == "bridgetrain.c" for e in graph.import_edges(root))
    (root / "toolbox" / "b.py").write_text("from .a import x\n")     # relative, at module level
    text, ok = graph.report(root)
    assert not ok and "CYCLE (2 modules): a, b" in text


def test_an_upward_module_level_import_fails(graph, tmp_path):
    root = _tree(tmp_path, {
        "toolbox/__init__.py": "", "toolbox/config.py": "", "toolbox/errors.py": "",
        "models/__init__.py": "", "models/span.py": "from bridgetrain.errors import E\n",
    })
    assert graph.report(root)[1]            # errors: the base layer, below models
    (root / "models" / "span.py").write_text("from bridgetrain.config import SCHEMA\n")
    text, ok = graph.report(root)
    assert not ok and "models.span -> config" in text and "MODULE LEVEL" in text


def test_a_deferred_cycle_through_the_catalogue_fails_one_elsewhere_does_not(graph, tmp_path):
    # the catalogue collects a declaration module (inside a function), which imports only the
    # declaration machinery; the component imports its declarations: no cycle through the catalogue
    root = _tree(tmp_path, {
        "toolbox/__init__.py": "",
        "toolbox/catalogue.py": "from bridgetrain.declarations import declare\n\n"
                                "def load_all():\n    import bridgetrain.declarations.span\n",
        "toolbox/declarations/__init__.py": "def declare(*args):\n    pass\n",
        "toolbox/declarations/span.py": "from bridgetrain.declarations import declare\n",
        "toolbox/components/__init__.py": "",
        "toolbox/components/span.py": "from bridgetrain.catalogue import series\n"
                                      "from bridgetrain.declarations import span as _declared\n",
        # a deliberate lazy import elsewhere: a deferred cycle, listed, not failed
        "toolbox/registry.py": "def names():\n    from bridgetrain import plugins\n",
        "toolbox/plugins.py": "from bridgetrain.registry import names\n",
        "models/__init__.py": "",
    })
    text, ok = graph.report(root)
    assert ok, text
    assert "cycles counting deferred imports too: 1" in text and "registry" in text
    assert "through the output catalogue or a declaration module, deferred imports counted: 0" in text
    # the catalogue collects by importing the component (today's load_all before issue 28 item 5)
    (root / "toolbox" / "catalogue.py").write_text("def load_all():\n    import bridgetrain.components.span\n")
    text, ok = graph.report(root)
    assert not ok, text
    assert "CATALOGUE CYCLE (2 modules): catalogue, components.span" in text
    assert "catalogue -> components.span  (toolbox/catalogue.py:2, deferred)" in text
    # a declaration module that imports code closes a cycle through it too
    (root / "toolbox" / "catalogue.py").write_text("def load_all():\n    import bridgetrain.declarations.span\n")
    (root / "toolbox" / "declarations" / "span.py").write_text(
        "from bridgetrain.declarations import declare\n\ndef f():\n    from bridgetrain.components import span\n")
    text, ok = graph.report(root)
    assert not ok and "CATALOGUE CYCLE (3 modules): catalogue, components.span, declarations.span" in text, text
