"""The package's shape: small modules and functions, few long signatures, no import circle."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "python" / "camsync"
MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 60  # lines of code, the docstring, comments and blank lines aside
MAX_PARAMETERS = 10
MAX_LONG_SIGNATURES = 3  # functions with more than MAX_PARAMETERS, click commands aside
MAX_TOP_LEVEL_MODULES = 12


def modules() -> dict[str, ast.Module]:
    return {".".join(p.relative_to(PACKAGE.parent).with_suffix("").parts): ast.parse(p.read_text())
            for p in sorted(PACKAGE.rglob("*.py"))}


def functions(tree: ast.Module):
    return [node for node in ast.walk(tree) if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))]


def code_lines(node, source_lines: list[str]) -> int:
    body = node.body
    has_doc = isinstance(body[0], ast.Expr) and isinstance(getattr(body[0], "value", None), ast.Constant)
    first = body[1].lineno if has_doc and len(body) > 1 else body[0].lineno
    lines = source_lines[first - 1:node.end_lineno]
    return sum(1 for line in lines if line.strip() and not line.strip().startswith("#"))


def parameters(node) -> int:
    a = node.args
    names = [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs]
    return len([name for name in names if name not in ("self", "cls")])


def is_click_command(node) -> bool:
    return any("command" in ast.unparse(d) or "click" in ast.unparse(d) for d in node.decorator_list)


def test_modules_and_functions_are_small():
    long_modules, long_functions = [], []
    for path in PACKAGE.rglob("*.py"):
        source = path.read_text().splitlines()
        if len(source) > MAX_MODULE_LINES:
            long_modules.append(f"{path.name}: {len(source)}")
        long_functions += [f"{path.name}:{f.name}" for f in functions(ast.parse("\n".join(source)))
                           if code_lines(f, source) > MAX_FUNCTION_LINES]
    assert not long_modules and not long_functions, (long_modules, long_functions)


def test_few_functions_take_more_than_ten_parameters():
    long = [f"{name}.{f.name}" for name, tree in modules().items() for f in functions(tree)
            if parameters(f) > MAX_PARAMETERS and not is_click_command(f)]
    assert len(long) <= MAX_LONG_SIGNATURES, long


def test_the_top_level_holds_few_modules():
    assert len([p for p in PACKAGE.glob("*.py") if p.name != "__init__.py"]) <= MAX_TOP_LEVEL_MODULES


def imported(name: str, tree: ast.Module, known: set[str]) -> set[str]:
    """The package's modules that a module imports at its top level (imports inside functions are
    deferred and cannot close a circle at import time)."""
    package = name if name.endswith("__init__") else name.rsplit(".", 1)[0]
    package = package.removesuffix(".__init__")
    out = set()
    for node in tree.body:
        if isinstance(node, ast.ImportFrom):
            base = package.split(".")[: len(package.split(".")) - node.level + 1] if node.level else []
            target = ".".join(base + ([node.module] if node.module else []))
            for alias in node.names:
                for candidate in (f"{target}.{alias.name}", target, f"{target}.__init__"):
                    if candidate in known:
                        out.add(candidate)
                        break
    return out - {name}


def test_no_import_circle():
    trees = modules()
    known = set(trees)
    graph = {name: imported(name, tree, known) for name, tree in trees.items()}
    state: dict[str, int] = {}

    def visit(node: str, path: list[str]):
        state[node] = 1
        for nxt in graph[node]:
            if state.get(nxt) == 1 and not nxt.endswith("__init__"):
                raise AssertionError(" -> ".join(path + [node, nxt]))
            if nxt not in state:
                visit(nxt, path + [node])
        state[node] = 2

    for name in graph:
        if name not in state:
            visit(name, [])
