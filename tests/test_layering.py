"""The package's import graph: one direction between any two modules, and the layers kept."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"


def _modules() -> dict[str, Path]:
    modules = {}
    for path in sorted((SRC / "privnav").rglob("*.py")):
        parts = path.relative_to(SRC).with_suffix("").parts
        modules[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return modules


def _graph() -> dict[str, set[str]]:
    """Module -> the privnav modules it imports, at the top or inside a function (a lazy import
    is still a dependency). A module importing its own package's ``__init__`` is not counted."""
    modules = _modules()
    graph: dict[str, set[str]] = {name: set() for name in modules}
    for name, path in modules.items():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                targets = [node.module, *(f"{node.module}.{a.name}" for a in node.names)]
            else:
                continue
            graph[name] |= {
                t for t in targets if t in modules and t != name and not name.startswith(t + ".")
            }
    return graph


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                return [*path[path.index(nxt) :], nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        path.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state and (found := visit(node)):
            return found
    return None


def test_no_two_modules_import_each_other_even_lazily():
    assert _cycle(_graph()) is None


def test_the_cycle_finder_finds_a_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


@pytest.mark.parametrize(
    ("module", "forbidden"),
    [
        # a config does not know its trainer
        ("privnav.training.train_config", "privnav.training.train"),
        ("privnav.evaluation.evaluate", "privnav.training.train"),
        ("privnav.hashes", "privnav.sim"),
        ("privnav.sim", "privnav.envs"),
        # both backends share experiment_plan
        ("privnav.experiments.ray_backend", "privnav.experiments.experiment"),
        # experiments run trainings and evaluations, never the other way
        ("privnav.training", "privnav.experiments"),
        ("privnav.evaluation", "privnav.experiments"),
        ("privnav.figures", "privnav.training"),  # figures take data
        ("privnav.navigation.navigator", "privnav.training"),  # it runs on a car
        ("privnav.deploy.parts", "privnav.training"),  # so do the car parts
        ("privnav.deploy.pilot", "privnav.training"),
        ("privnav.deploy.sim_link", "privnav.envs"),
        ("privnav.simserver.protocol", "privnav.envs"),  # the car's side of the socket
    ],
)
def test_lower_layers_never_import_higher_ones(module: str, forbidden: str):
    graph = _graph()
    reach, todo = set(), [m for m in graph if m == module or m.startswith(module + ".")]
    while todo:
        node = todo.pop()
        if node not in reach:
            reach.add(node)
            todo.extend(graph[node])
    assert forbidden not in reach, f"{module} reaches {forbidden}"


def test_the_navigator_and_its_map_import_neither_torch_nor_mujoco_nor_gymnasium() -> None:
    """So that they run on a car beside donkeycar (numpy and networkx): the navigator, its map
    file, the matchers it scores with (imported when a Navigator is made) and the car parts."""
    import subprocess
    import sys

    code = (
        "import sys, privnav.navigation.navigator, privnav.navigation.map, "
        "privnav.waypoints.matchers, privnav.deploy.parts, privnav.navigation.teach; "
        "print(sorted({m.split('.')[0] for m in sys.modules} & "
        "{'torch', 'mujoco', 'gymnasium', 'stable_baselines3', 'matplotlib'}))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"
