"""The package's layers import downwards only (README "What is where").

base (io, errors, threads, the version) < numerics < scenes < studies < the
command line.  A module may import its own layer and the ones below it, never
one above: numerics knows no scene, a scene no study.  Lazy imports inside
functions count too.
"""

import ast
import hashlib
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PKG = SRC / "sphsolver"
RANK = {"base": 0, "numerics": 1, "scenes": 2, "studies": 3, "cli": 4}
TOP_LEVEL = {"__init__": "base", "io": "base", "errors": "base", "threads": "base",
             "cli": "cli", "__main__": "cli"}


def layer(module):
    """Layer of a dotted module name under sphsolver (None for outside modules)."""
    parts = module.split(".")
    if parts[0] != "sphsolver":
        return None
    if len(parts) == 1:
        return "base"
    if parts[1] in RANK:
        return parts[1]
    return TOP_LEVEL[parts[1]]


def imports(path, source=None):
    """Dotted names of the sphsolver modules (or packages) that a file imports."""
    rel = path.relative_to(SRC).with_suffix("")
    package = list(rel.parts[:-1])
    for node in ast.walk(ast.parse(path.read_text() if source is None else source)):
        if isinstance(node, ast.ImportFrom):
            base = package[:len(package) - node.level + 1] if node.level else []
            target = ".".join(base + ([node.module] if node.module else []))
            for alias in node.names:
                full = f"{target}.{alias.name}"
                yield full if (SRC / Path(*full.split("."))).with_suffix(".py").exists() \
                    or (SRC / Path(*full.split("."))).is_dir() else target
        elif isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)


FILES = sorted(PKG.rglob("*.py"))


def test_every_module_has_a_layer():
    for path in FILES:
        mod = ".".join(path.relative_to(SRC).with_suffix("").parts)
        assert layer(mod.removesuffix(".__init__")) in RANK, mod


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(PKG)))
def test_imports_go_down(path):
    own = layer(".".join(path.relative_to(SRC).with_suffix("").parts).removesuffix(".__init__"))
    for target in imports(path):
        other = layer(target)
        assert other is None or RANK[other] <= RANK[own], (
            f"{path.relative_to(SRC)} ({own}) imports {target} ({other}), a layer above it")


def test_the_check_sees_an_upward_import():
    """The rule can fail: a numerics module importing a scene is caught."""
    probe = PKG / "numerics" / "_probe.py"          # never written: the source is given
    found = list(imports(probe, "def f():\n    from ..scenes import mixer\n"))
    assert found == ["sphsolver.scenes.mixer"]
    assert RANK[layer(found[0])] > RANK[layer("sphsolver.numerics._probe")]


def test_the_provenance_hash_reads_every_core_file():
    """io.CORE_FILES names files that exist, so core_sources_sha1 hashes them all."""
    from sphsolver import io
    assert all((PKG / name).is_file() for name in io.CORE_FILES), io.CORE_FILES
    empty = hashlib.sha1().hexdigest()[:12]
    assert io.provenance()["core_sources_sha1"] != empty
