"""The layer rules of ARCHITECTURE.md, read from the source (every import, function-level ones too)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import rotorrub

ROOT = Path(rotorrub.__file__).resolve().parent


def _modules() -> dict[str, Path]:
    mods = {}
    for path in ROOT.rglob("*.py"):
        parts = path.relative_to(ROOT.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        mods[name] = path
    return mods


MODULES = _modules()


def _imports(name: str, path: Path) -> set[str]:
    """The rotorrub modules ``name`` imports anywhere in its source (TYPE_CHECKING blocks included)."""
    is_pkg = path.name == "__init__.py"
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".") if is_pkg else name.split(".")[:-1]
                base = base[: len(base) - (node.level - 1)]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            subs = [f"{module}.{a.name}" for a in node.names]
            targets = [t for t in subs if t in MODULES] or [module]
        else:
            continue
        for t in targets:
            while t and t not in MODULES:
                t = t.rpartition(".")[0]
            if t and t != name and t.startswith("rotorrub"):
                found.add(t)
    return found


GRAPH = {name: _imports(name, path) for name, path in MODULES.items()}


def _cycles() -> list[list[str]]:
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in GRAPH[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in GRAPH:
        if v not in index:
            visit(v)
    return out


def _in(module: str, packages: tuple[str, ...]) -> bool:
    return any(module == p or module.startswith(p + ".") for p in packages)


def test_the_import_graph_is_read():
    """The reader sees known edges (so an empty graph cannot pass the rules below)."""
    assert "rotorrub.dynamics.integrate.solvers" in GRAPH["rotorrub.rotor.specs"]
    assert "rotorrub.rotor.models.rotor" in GRAPH["rotorrub.rotor.simulation"]
    assert len(GRAPH) > 50


def test_no_import_cycle():
    assert _cycles() == []


def _imports_outside(upper: str, allowed: tuple[str, ...]) -> list[str]:
    """Edges from modules in ``upper`` to rotorrub modules outside ``upper`` and ``allowed``."""
    return sorted(f"{m} -> {t}" for m, targets in GRAPH.items() if _in(m, (upper,))
                  for t in targets if not _in(t, (upper,) + allowed))


@pytest.mark.parametrize("upper, allowed", [
    ("rotorrub.dynamics", ()),
    ("rotorrub.errors", ("rotorrub.dynamics.errors",)),
    ("rotorrub.version", ()),
    ("rotorrub.files", ("rotorrub.errors", "rotorrub.dynamics", "rotorrub.version")),
    ("rotorrub.rotor.params", ("rotorrub.errors", "rotorrub.dynamics")),
    ("rotorrub.rotor.specs", ("rotorrub.rotor.params", "rotorrub.errors", "rotorrub.dynamics")),
    ("rotorrub.rotor.models", ("rotorrub.rotor.params", "rotorrub.errors", "rotorrub.dynamics")),
    ("rotorrub.rotor", ("rotorrub.errors", "rotorrub.dynamics", "rotorrub.files", "rotorrub.version")),
    ("rotorrub.sweeps", ("rotorrub.rotor", "rotorrub.errors", "rotorrub.dynamics", "rotorrub.files", "rotorrub.version")),
    ("rotorrub.reproduce", ("rotorrub.sweeps", "rotorrub.rotor", "rotorrub.errors", "rotorrub.dynamics", "rotorrub.files",
                            "rotorrub.version")),
])
def test_layers_import_downwards_only(upper, allowed):
    """Each layer imports only itself and the layers named below it (ARCHITECTURE.md, "Layers")."""
    assert _imports_outside(upper, allowed) == []


def _calls(path: Path, attribute: str) -> list[ast.Call]:
    return [node for node in ast.walk(ast.parse(path.read_text()))
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == attribute]


def test_one_writer_writes_every_file():
    """Figures only through outputs.save_figure, NetCDF only through io.write_netcdf, Zarr only in the store modules.

    A result's own ``to_netcdf`` method is allowed where it hands its Dataset to ``write_netcdf``.
    """
    zarr_writers = {"rotorrub.files.stores", "rotorrub.sweeps.store"}
    found = []
    for name, path in MODULES.items():
        if _calls(path, "savefig") and name != "rotorrub.files.outputs":
            found.append(f"{name} calls .savefig() (use outputs.save_figure)")
        for call in _calls(path, "to_zarr"):  # xarray's own: with its keywords, or on a Dataset
            receiver = call.func.value
            raw = ({k.arg for k in call.keywords} & {"mode", "group", "consolidated", "encoding"}
                   or (isinstance(receiver, ast.Call) and getattr(receiver.func, "attr", "") == "to_dataset")
                   or (isinstance(receiver, ast.Name) and receiver.id in ("ds", "dataset", "template")))
            if raw and name not in zarr_writers:
                found.append(f"{name} writes Zarr with .to_zarr() (use stores.Store)")
        tree = ast.parse(path.read_text())
        for fn in ast.walk(tree):
            if isinstance(fn, ast.FunctionDef) and fn.name == "to_netcdf":
                names = {n.func.id if isinstance(n.func, ast.Name) else getattr(n.func, "attr", "")
                         for n in ast.walk(fn) if isinstance(n, ast.Call)}
                if "write_netcdf" not in names:
                    found.append(f"{name}.{fn.name} does not write through io.write_netcdf")
        if name != "rotorrub.rotor.datasets":
            for call in _calls(path, "to_netcdf"):
                receiver = call.func.value
                if isinstance(receiver, ast.Call) and getattr(receiver.func, "attr", "") == "to_dataset":
                    found.append(f"{name} writes a Dataset with .to_netcdf() (use io.write_netcdf)")
                if isinstance(receiver, ast.Name) and receiver.id in ("ds", "dataset", "template"):
                    found.append(f"{name} writes a Dataset with .to_netcdf() (use io.write_netcdf)")
    assert not found, found


def test_the_dynamics_tests_never_touch_the_rotor():
    """tests/dynamics runs the generic library on Lorenz, Duffing, Henon, Ueda...: no rotorrub outside rotorrub.dynamics."""
    found = []
    for path in sorted((Path(__file__).parent / "dynamics").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) and not node.level else [])
            found += [f"{path.name} imports {n}" for n in names
                      if (n == "rotorrub" or n.startswith("rotorrub.")) and not _in(n, ("rotorrub.dynamics",))
                      or n in ("commandline", "reference_model")]
    assert found == []


def test_no_plain_function_of_the_cli_takes_more_than_15_parameters():
    """A command's many options arrive in its click-decorated function; what it calls takes a spec, not a flag soup."""
    found = []
    for name, path in MODULES.items():
        if not _in(name, ("rotorrub.cli",)):
            continue
        for fn in ast.walk(ast.parse(path.read_text())):
            if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)) and not fn.decorator_list:
                a = fn.args
                count = len(a.posonlyargs) + len(a.args) + len(a.kwonlyargs) + bool(a.vararg) + bool(a.kwarg)
                if count > 15:
                    found.append(f"{name}.{fn.name} takes {count} parameters")
    assert found == []


# ---- one rotor-model interface ------------------------------------------------

# Arrays that are one state (a plain index is a state's) and arrays of states along their last axis (rows
# first: only the last index of ``A[rows, k]`` is a state's), by the names the code gives them.
STATE_VECTORS = {"y", "y0", "y_final", "y_old", "y_new", "state", "trial", "final", "final_state", "eq_state", "corner"}
STATE_ROWS = {"starts", "poincare", "samples", "pts", "longer", "dense", "d", "mid", "ts", "pm", "time_series", "keyphasor",
              "final_state", "vecs", "states", "traj"}
# Where a state's index may be written: the models' own package (the kernels and rotorrub.rotor.models.model).
STATE_LAYOUT_OWNER = "rotorrub.rotor.models"
SCANNED = ("rotorrub.rotor", "rotorrub.sweeps", "rotorrub.cli", "rotorrub.reproduce")


def _int_literal(node: ast.AST) -> bool:
    """An integer written in the source: ``4``, ``-1``, a slice ``4:8`` or a list/tuple of them (``[0, 2]``)."""
    if isinstance(node, ast.Constant):
        return isinstance(node.value, int) and not isinstance(node.value, bool)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        return _int_literal(node.operand)
    if isinstance(node, ast.Slice):
        bounds = [b for b in (node.lower, node.upper) if b is not None]
        return bool(bounds) and all(_int_literal(b) for b in bounds)
    if isinstance(node, (ast.List, ast.Tuple)):
        return bool(node.elts) and all(_int_literal(e) for e in node.elts)
    return False


def _state_index_literals(tree: ast.AST) -> list[tuple[int, str]]:
    """``(line, source)`` of every ``A[..., k]`` / ``A[k]`` on a state array ``A`` with a literal state index ``k``,
    and every literal tuple of four consecutive state indices (``(4, 5, 6, 7)``: a station written by hand)."""
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Subscript):
            value = node.value
            name = value.id if isinstance(value, ast.Name) else value.attr if isinstance(value, ast.Attribute) else None
            index = node.slice
            if isinstance(index, ast.Tuple):
                # The state axis is the last one; rows before it (``[:, 0]``, ``[ok, 8]``) do not matter.
                literal = name in STATE_ROWS | STATE_VECTORS and _int_literal(index.elts[-1])
            else:
                literal = name in STATE_VECTORS and _int_literal(index)
            if literal:
                out.append((node.lineno, ast.unparse(node)))
        elif isinstance(node, (ast.Tuple, ast.List)) and len(node.elts) == 4 and all(
                isinstance(e, ast.Constant) and type(e.value) is int for e in node.elts):
            values = [e.value for e in node.elts]
            if values == list(range(values[0], values[0] + 4)) and values[0] > 0:
                out.append((node.lineno, ast.unparse(node)))
    return sorted(out)


def test_state_indices_live_in_the_models_only():
    """No state index written outside rotorrub.rotor.models: the rotor layer, sweeps, command line and
    reproduction read the layout from the model (rotorrub.rotor.models.model.RotorModel: stations, pinned states)."""
    found = []
    for name, path in sorted(MODULES.items()):
        if not _in(name, SCANNED) or _in(name, (STATE_LAYOUT_OWNER,)):
            continue
        found += [f"{name}:{line}: {text}" for line, text in _state_index_literals(ast.parse(path.read_text()))]
    assert found == []


def test_the_state_index_scan_sees_what_it_looks_for():
    """The scan flags the patterns the rule is about (so an empty result means something)."""
    flagged = _state_index_literals(ast.parse(
        "y[4:8] = 0.0\nstarts[:, 4:8] = 0.0\nr = np.hypot(starts[:, 4], starts[:, 6])\n"
        "frozen = (4, 5, 6, 7)\npts = r.poincare[:, [0, 2]]\nx1 = pts[:, 0]\nrows = d[:, 0] - d[:, 8]\n"
        "y0[4] += 0.01\n"))
    assert [line for line, _ in flagged] == [1, 2, 3, 3, 4, 5, 6, 7, 7, 8]
    assert _state_index_literals(ast.parse("y[model.disk.x] = 1.0\nfirst = pts[0]\nz = xs[:, 0]\nlast = samples[-1]\n")) == []


# ---- the layout -----------------------------------------------------------------------------------------

ROOT_MODULES = {"__init__", "__main__", "errors", "version"}
ROOT_PACKAGES = {"dynamics", "rotor", "files", "sweeps", "reproduce", "cli"}


def test_the_package_root_holds_four_modules_and_the_six_packages():
    """ARCHITECTURE.md, "Layout": the only modules at the root, the two libraries and what sits above them."""
    assert {p.stem for p in ROOT.glob("*.py")} == ROOT_MODULES
    assert {p.name for p in ROOT.iterdir() if (p / "__init__.py").exists()} == ROOT_PACKAGES


def test_the_dynamics_library_has_its_own_errors_and_compile_helper():
    """rotorrub.dynamics could be published on its own: its exceptions and its numba helper are its own."""
    assert {"rotorrub.dynamics.errors", "rotorrub.dynamics._jit"} <= set(MODULES)


def test_the_tests_mirror_the_tree():
    """tests/ has one folder per package of the root (and its data); nothing else."""
    tests = Path(__file__).parent
    folders = {p.name for p in tests.iterdir() if p.is_dir() and not p.name.startswith((".", "__"))}
    assert folders == ROOT_PACKAGES | {"data"}


def test_the_source_names_no_issue_and_the_model_document_by_its_path():
    """Docstrings and comments (the tests' too) say what the code does, not which issue asked for it; the model
    is docs/model.md."""
    import re

    pattern = re.compile(r"(?i:\bissue ?#?\d+|\bitems? \d+\b|\bpart \d+ of\b)|\bMODEL\.md\b")
    assert [bool(pattern.search(s)) for s in ("(issue 25)", "Issue #3", "item 2", "MODEL.md", "docs/model.md")] == [
        True, True, True, True, False]
    found = []
    tests = Path(__file__).resolve().parent
    paths = [p for p in ROOT.rglob("*") if p.suffix in (".py", ".toml")] + [
        p for p in tests.rglob("*.py") if p.resolve() != Path(__file__).resolve()]
    for path in sorted(p for p in paths if "__pycache__" not in p.parts):
        for k, line in enumerate(path.read_text().splitlines(), 1):
            if pattern.search(line):
                found.append(f"{path}:{k}: {line.strip()}")
    assert found == []
