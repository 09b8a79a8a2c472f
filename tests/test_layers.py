"""The packages are layered as the README's map says: no package imports one above it.

Bottom up: the base modules (units, errors, tables, linalg, atmosphere, io, results, signals,
sensors, laws, compile_process)
→ control → config → engine, drivetrain → aircraft → prediction → sim → batch → studies →
report → cli. Imports under ``if TYPE_CHECKING:`` are annotations only and do not count.
"""

from __future__ import annotations

import ast
from pathlib import Path

import chase

SRC = Path(chase.__file__).parent
BASE = ("units", "errors", "tables", "linalg", "atmosphere", "io", "results", "signals", "sensors",
        "laws", "compile_process")  # fmt: skip
LAYERS = (
    BASE,
    ("control",),
    ("config",),
    ("engine", "drivetrain"),
    ("aircraft",),
    ("prediction",),
    ("sim",),
    ("batch",),
    ("studies",),
    ("report",),
    ("cli",),
)
RANK = {name: i for i, names in enumerate(LAYERS) for name in names}
#: upward imports that are known and allowed (module, imported module): none
ALLOWED: set[tuple[str, str]] = set()


def _type_checking(node: ast.AST) -> bool:
    return isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test)


def _imports(tree: ast.AST):
    """Modules of chase imported anywhere in the tree, except under ``if TYPE_CHECKING:``."""
    stack = [tree]
    while stack:
        node = stack.pop()
        if _type_checking(node):
            continue
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module == "chase":
                yield from (f"chase.{a.name}" for a in node.names)
            elif node.module.startswith("chase."):
                yield node.module
        elif isinstance(node, ast.Import):
            yield from (a.name for a in node.names if a.name.startswith("chase."))
        stack.extend(ast.iter_child_nodes(node))


def test_every_module_has_a_layer():
    names = {p.stem for p in SRC.glob("*.py")} - {"__init__", "__main__"}
    names |= {p.name for p in SRC.iterdir() if (p / "__init__.py").is_file()}
    unplaced = sorted(n for n in names if n not in RANK)
    assert not unplaced, f"modules without a layer in the README's map: {unplaced}"


def test_no_package_imports_one_above_it():
    offenders = []
    for path in SRC.rglob("*.py"):
        rel = path.relative_to(SRC)
        if rel.parts[0] in ("__init__.py", "__main__.py"):
            continue
        me = rel.parts[0].removesuffix(".py")
        for module in _imports(ast.parse(path.read_text(encoding="utf-8"))):
            other = module.split(".")[1]
            if other not in RANK or other == me or (rel.as_posix(), module) in ALLOWED:
                continue
            if RANK[other] > RANK[me] or (RANK[other] == RANK[me] and me not in BASE):
                offenders.append(f"{rel} ({me}) imports {module}")
    assert not offenders, offenders
