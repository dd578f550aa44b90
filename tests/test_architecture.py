"""The rule of the arrows (docs: the README's architecture section): every import of every module
of ``shapeshaper/`` (top-level and function-local, ``import x`` and ``from x import y``, relative
ones resolved) goes only where :data:`ALLOWED` lets its room go.

Rooms: each subpackage is one (``ct``, ``shapes``, ``world``, ...); the modules directly in the
package (``config``, ``errors``, ``atomic``, ``goal``, ...) are the room ``ground``, except
``metrics``, a room of its own on floor 1; the package's ``__init__`` (the lazy public API) and
``__main__`` belong to the room ``cli``. Print the table for the README with
``python tests/test_architecture.py``.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = "shapeshaper"
ROOT = Path(__file__).resolve().parents[1] / PACKAGE

ALLOWED: dict[str, frozenset[str]] = {
    "ground": frozenset(),
    "ct": frozenset({"ground"}),
    "shapes": frozenset({"ground", "ct"}),
    "metrics": frozenset({"ground", "shapes"}),
    "world": frozenset({"ground", "metrics", "shapes", "motor"}),
    "motor": frozenset({"ground", "metrics", "ct", "shapes", "world"}),
    "vision": frozenset({"ground", "metrics", "ct", "shapes", "world"}),
    "learning": frozenset({"ground", "metrics", "ct", "shapes", "world", "motor"}),
    "lesson": frozenset({"ground", "metrics", "ct", "shapes", "world", "motor", "vision", "learning"}),
    "inspect": frozenset({"ground", "metrics", "ct", "shapes", "world", "motor", "vision", "learning", "lesson"}),
    "env": frozenset({"ground", "metrics", "ct", "shapes", "world", "motor", "vision", "learning", "lesson",
                      "inspect"}),
    "curriculum": frozenset({"ground", "metrics", "ct", "shapes", "world", "motor", "vision", "learning", "lesson",
                             "inspect"}),
    "cli": frozenset({"ground", "metrics", "ct", "shapes", "world", "motor", "vision", "learning", "lesson",
                      "inspect", "env", "curriculum"}),
}
"""Which rooms each room may import (besides itself): down a floor, or sideways where the
architecture's must-not-import table does not forbid it. Floors: ``ground``; 1 ``ct``,
``shapes``, ``metrics`` (which measures polylines with ``shapes.geometry``); 2 ``world``, ``motor``, ``vision``;
3 ``learning``; 4 ``lesson``;
5 ``inspect``, ``env``, ``curriculum``; top ``cli``."""

FORBIDDEN_MODULES: dict[str, frozenset[str]] = {
    "vision": frozenset({"shapeshaper.world.execute", "shapeshaper.world.reach"}),
}
"""Modules a room must not import although their room is allowed: the eyes know the world's
cameras and layout, not the arm's controller."""

EXCEPTIONS: frozenset[tuple[str, str]] = frozenset({
    ("shapeshaper.goal", "shapeshaper.ct.graph"),  # the CMG as a ShapeGraph (critical-point types only)
})
"""(importer, imported) pairs allowed against the table."""


def module_name(path: Path, root: Path = ROOT) -> str:
    """The dotted module name of a file of the package."""
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def room_of(module: str, root: Path = ROOT) -> str | None:
    """The room of a module of the package (None outside it): its subpackage; ``metrics``; ``cli``
    for the package's ``__init__`` and ``__main__``; ``ground`` for every other module directly in
    the package (``config``, ``errors``, ``atomic``, ``goal``, ``home``, ``masks``, ``media``...)."""
    parts = module.split(".")
    if parts[0] != PACKAGE:
        return None
    if len(parts) == 1 or parts[1] == "__main__":
        return "cli"
    if parts[1] == "metrics":
        return "metrics"
    if (root / parts[1]).is_dir():
        return parts[1]
    return "ground"


def _is_module(module: str, root: Path = ROOT) -> bool:
    rel = Path(*module.split(".")[1:]) if "." in module else Path()
    base = root / rel
    return base.with_suffix(".py").is_file() or (base / "__init__.py").is_file()


def _package_reexports(package: str, root: Path = ROOT) -> dict[str, str]:
    """Names a package's ``__init__`` takes from its modules: {name: module}, including the root
    package's lazy public API (its ``_LAZY`` table)."""
    rel = Path(*package.split(".")[1:]) if "." in package else Path()
    init = root / rel / "__init__.py"
    if not init.is_file():
        return {}
    tree = ast.parse(init.read_text(encoding="utf-8"))
    out: dict[str, str] = {}
    for node in tree.body:
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            for a in node.names:
                out[a.asname or a.name] = node.module
        if isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            if any(isinstance(t, ast.Name) and t.id == "_LAZY" for t in targets) and isinstance(node.value, ast.Dict):
                for k, v in zip(node.value.keys, node.value.values):
                    if isinstance(k, ast.Constant) and isinstance(v, ast.Tuple) and isinstance(v.elts[0], ast.Constant):
                        out[k.value] = v.elts[0].value
    return out


def imports_of(source: str, module: str, *, is_package: bool = False, root: Path = ROOT) -> list[tuple[str, int]]:
    """Every module of the package that ``source`` (the text of ``module``) imports, with its line:
    top-level and function-local imports alike, relative ones resolved; ``from pkg import name``
    is ``pkg.name`` when that is a module, else the module ``pkg``'s ``__init__`` takes ``name``
    from, else ``pkg``."""
    tree = ast.parse(source)
    here = module.split(".") if is_package else module.split(".")[:-1]
    out: list[tuple[str, int]] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(a.name, node.lineno) for a in node.names if a.name.split(".")[0] == PACKAGE]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here[: len(here) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != PACKAGE:
                continue
            reexports = _package_reexports(target, root)
            for a in node.names:
                if a.name != "*" and _is_module(f"{target}.{a.name}", root):
                    out.append((f"{target}.{a.name}", node.lineno))
                elif a.name in reexports and reexports[a.name].split(".")[0] == PACKAGE:
                    out.append((reexports[a.name], node.lineno))
                else:
                    out.append((target, node.lineno))
    return out


def violations(module: str, imported: list[tuple[str, int]], root: Path = ROOT) -> list[str]:
    """The imports that break the rule, one line each (``importer:line -> imported (rooms)``)."""
    room = room_of(module, root)
    bad = []
    for target, line in dict.fromkeys(imported):
        other = room_of(target, root)
        if other is None or (module, target) in EXCEPTIONS:
            continue
        forbidden = any(target == m or target.startswith(m + ".") for m in FORBIDDEN_MODULES.get(room, ()))
        if forbidden or (other != room and other not in ALLOWED[room]):
            bad.append(f"{module}:{line} -> {target} ({room} -> {other})")
    return bad


def package_violations(root: Path = ROOT) -> list[str]:
    out = []
    for path in sorted(root.rglob("*.py")):
        module = module_name(path, root)
        found = violations(module, imports_of(path.read_text(encoding="utf-8"), module,
                                              is_package=path.name == "__init__.py", root=root), root)
        out += found
    return out


def allowed_table_markdown() -> str:
    """:data:`ALLOWED` (with :data:`FORBIDDEN_MODULES` and :data:`EXCEPTIONS`) as the README shows it."""
    order = list(ALLOWED)
    rows = ["| room | may import (besides itself) |", "|---|---|"]
    for room, ok in ALLOWED.items():
        rooms = ", ".join(f"`{r}`" for r in sorted(ok, key=order.index)) or "nothing"
        no = FORBIDDEN_MODULES.get(room)
        if no:
            rooms += " (not " + ", ".join(f"`{m.removeprefix(PACKAGE + '.')}`" for m in sorted(no)) + ")"
        rows.append(f"| `{room}` | {rooms} |")
    ground = ", ".join(f"`{p.stem}`" for p in sorted(ROOT.glob("*.py"))
                       if not p.stem.startswith("__") and room_of(f"{PACKAGE}.{p.stem}") == "ground")
    notes = [f"`ground` is the modules directly in `{PACKAGE}/` ({ground}); `metrics` is its own room beside "
             f"them; `cli` includes the package's `__init__` and `__main__`."]
    notes += [f"Exception: `{a.removeprefix(PACKAGE + '.')}` imports `{b.removeprefix(PACKAGE + '.')}`."
              for a, b in sorted(EXCEPTIONS)]
    return "\n".join(rows + [""] + notes)


def test_every_room_is_in_the_table():
    rooms = {room_of(module_name(p)) for p in ROOT.rglob("*.py")}
    assert rooms <= set(ALLOWED), sorted(rooms - set(ALLOWED))
    for room, ok in ALLOWED.items():
        assert ok <= set(ALLOWED) and room not in ok


def test_no_import_goes_against_the_rule():
    bad = package_violations()
    assert not bad, "imports against the rule of the arrows:\n" + "\n".join(bad)


def test_the_readme_shows_this_table():
    """The README's architecture section shows exactly the table this test checks."""
    readme = (ROOT.parent / "README.md").read_text(encoding="utf-8")
    assert allowed_table_markdown() in readme, "README out of date: run `python tests/test_architecture.py`"


@pytest.mark.parametrize("source, module, is_package, expect", [
    ("from shapeshaper.lesson.observe import observe\n", "shapeshaper.learning.fake", False,
     ["shapeshaper.learning.fake:1 -> shapeshaper.lesson.observe (learning -> lesson)"]),
    ("def f():\n    import shapeshaper.cli.demo\n", "shapeshaper.lesson.fake", False,
     ["shapeshaper.lesson.fake:2 -> shapeshaper.cli.demo (lesson -> cli)"]),
    ("def f():\n    from ..world import reach\n", "shapeshaper.vision.fake", False,
     ["shapeshaper.vision.fake:2 -> shapeshaper.world.reach (vision -> world)"]),
    ("from shapeshaper.world import solve_tip_ik\n", "shapeshaper.vision.fake", False,
     ["shapeshaper.vision.fake:1 -> shapeshaper.world.reach (vision -> world)"]),
    ("from ..lesson import teach\n", "shapeshaper.world.fake", False,
     ["shapeshaper.world.fake:1 -> shapeshaper.lesson.teach (world -> lesson)"]),
    ("from . import fake2\nfrom .. import teach\n", "shapeshaper.world", True,
     ["shapeshaper.world:2 -> shapeshaper.lesson.teach (world -> lesson)"]),
    ("from shapeshaper import teach\n", "shapeshaper.learning.fake", False,
     ["shapeshaper.learning.fake:1 -> shapeshaper.lesson.teach (learning -> lesson)"]),
    ("from shapeshaper.ct import analyze\n", "shapeshaper.world.fake", False,
     ["shapeshaper.world.fake:1 -> shapeshaper.ct.analysis (world -> ct)"]),
    ("from shapeshaper.ct import analyze\nfrom shapeshaper import config\nimport numpy\n", "shapeshaper.learning.fake",
     False, []),
])
def test_the_checker_reports_an_upward_import(source, module, is_package, expect):
    """A fake module with an import against the rule is reported (so the test above can fail)."""
    assert violations(module, imports_of(source, module, is_package=is_package)) == expect


if __name__ == "__main__":  # the table for the README
    print(allowed_table_markdown())
