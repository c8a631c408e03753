"""The house's structure, read from the source: one installed name, no import circle (imports
inside functions included), and no datapath family named outside its folder."""

import ast

from tests.house.imports import PACKAGES, ROOT, circles, import_graph, module_files

#: The design card's folders, importable only as ``tangent_unit.<name>``.
FOLDERS = [name.rpartition(".")[2] for name in PACKAGES if name != "tangent_unit"]


def _sources():
    """Every Python file of the package, the tests and the doc generators."""
    files = list(module_files().values())
    files += sorted((ROOT / "tests").rglob("*.py")) + sorted((ROOT / "docs").rglob("*.py"))
    return [(path, ast.parse(path.read_text(encoding="utf-8"), filename=str(path)))
            for path in files]


def test_no_import_circle():
    assert circles(import_graph()) == []


def test_a_planted_circle_is_found():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert circles(graph) == [["a", "b", "c"]]


def test_every_import_is_of_the_one_installed_name():
    """``import models`` would be a second copy of the package (and a name that collides
    with any other project's ``models``)."""
    found = []
    for path, tree in _sources():
        for node in ast.walk(tree):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                     [node.module] if isinstance(node, ast.ImportFrom) and not node.level
                     else [])
            for name in names:
                if name and name.split(".")[0] in FOLDERS:
                    found.append(f"{path.relative_to(ROOT)}:{node.lineno}: {name}")
    assert found == []


def _family_names():
    from tangent_unit.models.families import FAMILIES
    return set(FAMILIES)


def _dispatches(path, tree, names):
    """Where ``tree`` chooses by a datapath family's name: a comparison of ``r_from``,
    ``family`` or a node's ``params["key"]`` with one, a table indexed by ``r_from``, an
    ``is_classic`` or ``isinstance(..., ClassicConfig)`` test."""
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Compare):
            parts = [node.left, *node.comparators]
            named = [p for p in parts if isinstance(p, ast.Attribute)
                     and p.attr in ("r_from", "family")]
            literal = [p.value for p in parts if isinstance(p, ast.Constant)]
            literal += [e.value for p in parts if isinstance(p, (ast.Tuple, ast.List))
                        for e in p.elts if isinstance(e, ast.Constant)]
            if named and set(literal) & names:
                found.append(f"{path}:{node.lineno}")
            keyed = [p for p in parts if isinstance(p, ast.Subscript)
                     and isinstance(p.slice, ast.Constant) and p.slice.value == "key"]
            if keyed and set(literal) & names:
                found.append(f'{path}:{node.lineno}: ["key"]')
        if (isinstance(node, ast.Subscript) and isinstance(node.slice, ast.Attribute)
                and node.slice.attr == "r_from"):
            found.append(f"{path}:{node.lineno}: [r_from]")
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                and node.func.id == "is_classic"):
            found.append(f"{path}:{node.lineno}: is_classic")
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                and node.func.id == "isinstance" and len(node.args) == 2
                and isinstance(node.args[1], ast.Name) and node.args[1].id == "ClassicConfig"):
            found.append(f"{path}:{node.lineno}: isinstance ClassicConfig")
    return found


def test_no_datapath_family_is_named_outside_its_folder():
    """The package and its doc generators (not the tests, which pick presets by family) ask
    a configuration's family; only models/families/ names one."""
    families = ROOT / "models" / "families"
    names = _family_names()
    found = []
    for path, tree in _sources():
        inside = families in path.parents
        if not inside and ROOT / "tests" not in path.parents:
            found += _dispatches(path.relative_to(ROOT), tree, names)
    assert found == []


def test_a_planted_family_dispatch_is_found():
    tree = ast.parse('if config.r_from == "nxz":\n    pass\n'
                     'steps = STEPS[config.r_from]\nif is_classic(config):\n    pass\n'
                     'if node.params["key"] == "ny":\n    pass\n'
                     'if isinstance(config, ClassicConfig):\n    pass\n')
    assert _dispatches("x.py", tree, _family_names()) == [
        "x.py:1", "x.py:3: [r_from]", "x.py:4: is_classic", 'x.py:6: ["key"]',
        "x.py:8: isinstance ClassicConfig"]


def test_the_models_import_no_hardware_but_the_keys_rtl():
    """models/ is NumPy: only a formula (9) key's own RTL index (models/families/*/rtl.py,
    loaded where the RTL is built) imports Amaranth or the RTL."""
    models = ROOT / "models"
    found = []
    for path, tree in _sources():
        if models not in path.parents or path.name == "rtl.py":
            continue
        for node in ast.walk(tree):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                     [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            for name in names:
                if name.split(".")[0] == "amaranth" or name.startswith("tangent_unit.rtl"):
                    found.append(f"{path.relative_to(ROOT)}:{node.lineno}: {name}")
    assert found == []


def test_the_packaged_folders_are_the_layouts():
    """setup.py cannot import the package it installs: its folder list is a copy of
    tangent_unit._layout.SUBPACKAGES, held to it here."""
    from tangent_unit._layout import SUBPACKAGES
    tree = ast.parse((ROOT / "setup.py").read_text(encoding="utf-8"))
    folders = next(ast.literal_eval(node.value) for node in tree.body
                   if isinstance(node, ast.Assign) and node.targets[0].id == "FOLDERS")
    assert folders == SUBPACKAGES
