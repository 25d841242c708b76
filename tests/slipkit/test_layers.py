"""The layering of the packages (import-linter's contract in pyproject.toml), no
import cycles between modules, and ruff clean."""

import shutil
import subprocess
import sys
from pathlib import Path

import grimp

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("slipkit", "recognize", "execute", "robots")


def _tool(name):
    return shutil.which(name, path=str(Path(sys.executable).parent)) or name


def test_layers_contract_is_kept():
    completed = subprocess.run([_tool("lint-imports")], capture_output=True, text=True, cwd=ROOT)
    assert completed.returncode == 0, completed.stdout[-3000:]
    assert "Contracts: 1 kept, 0 broken" in completed.stdout


def test_core_imports_nothing_else_of_the_project():
    graph = grimp.build_graph(*PACKAGES)
    for module in graph.find_descendants("slipkit.core") | {"slipkit.core"}:
        for imported in graph.find_modules_directly_imported_by(module):
            assert imported.startswith("slipkit.core"), f"{module} imports {imported}"


def test_no_import_cycles_between_modules():
    graph = grimp.build_graph(*PACKAGES)
    modules = sorted(graph.modules)
    edges = {m: graph.find_modules_directly_imported_by(m) for m in modules}
    # Tarjan's strongly connected components: a cycle is a component of two or more.
    index, low, stack, on_stack, cycles, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = set()
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.add(w)
                if w == v:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    sys.setrecursionlimit(10000)
    for module in modules:
        if module not in index:
            visit(module)
    assert not cycles, cycles


def test_ruff_is_clean():
    completed = subprocess.run([_tool("ruff"), "check", "."], capture_output=True, text=True, cwd=ROOT)
    assert completed.returncode == 0, completed.stdout[-3000:]
