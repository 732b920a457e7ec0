"""The four folders install as one import package; every package folder is declared."""
from __future__ import annotations

import configparser
from pathlib import Path

from bridgetrain.models import presets

ROOT = Path(__file__).resolve().parents[2]
FOLDER_TO_PACKAGE = {"toolbox": "bridgetrain", "models": "bridgetrain.models",
                     "nonlinear": "bridgetrain.nonlinear", "studies": "bridgetrain.studies"}


def _setup_cfg():
    cfg = configparser.ConfigParser()
    cfg.read(ROOT / "setup.cfg")
    packages = {p.strip() for p in cfg["options"]["packages"].split() if p.strip()}
    dirs = {}
    for line in cfg["options"]["package_dir"].strip().splitlines():
        name, folder = (s.strip() for s in line.split("="))
        dirs[name] = folder
    return packages, dirs


def test_every_folder_with_init_is_a_listed_package():
    packages, dirs = _setup_cfg()
    folder_of = {v: k for k, v in dirs.items()}
    for init in ROOT.glob("*/**/__init__.py"):
        rel = init.parent.relative_to(ROOT)
        if rel.parts[0] in ("tests", "bench", "build") or rel.parts[0].startswith("."):
            continue
        top = rel.parts[0]
        assert top in folder_of, f"{rel} is not under a package_dir folder"
        name = ".".join([folder_of[top], *rel.parts[1:]])
        assert name in packages, f"{rel} holds an __init__.py but {name} is not in setup.cfg packages"


def test_package_dir_is_the_design_card_mapping():
    _, dirs = _setup_cfg()
    assert dirs == {pkg: folder for folder, pkg in FOLDER_TO_PACKAGE.items()}


def test_subpackages_import_and_data_files_are_installed():
    import bridgetrain.models
    import bridgetrain.nonlinear
    import bridgetrain.studies  # noqa: F401

    assert "steel-composite-33.6" in presets.span_names()
    assert {"steel-27", "steel-18.2", "benchmark-vbi-25", "benchmark-hslm-15"} <= set(presets.span_names())
    assert {"12-132-loaded", "12-132-empty"} <= set(presets.wagon_names())
    for name in presets.span_names():
        assert presets.span_meta(name)["source"], name
    assert bridgetrain.__version__


def test_every_data_file_is_installed():
    """Each file under models/data in the source tree is in the installed package (package_data)."""
    from importlib import resources

    source = ROOT / "models" / "data"
    files = [p for p in source.rglob("*") if p.is_file() and "__pycache__" not in p.parts]
    installed = resources.files("bridgetrain.models").joinpath("data")
    for p in files:
        rel = p.relative_to(source)
        assert installed.joinpath(*rel.parts).is_file(), f"models/data/{rel} is missing from the installed package"
