"""Library text says what the code does: no history markers, short module docstrings.

Comments and docstrings state what the code does and why, in the present tense; measurement
records and history live in study results, the report and git. The checks read comments
(``tokenize``) and docstrings (``ast``) only, so a variable named ``s1`` in code is not flagged.
"""

import ast
import io
import re
import tokenize
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LIBRARY_FOLDERS = ("systems", "planning", "diagrams", "analysis", "tuning", "experiments", "models",
                   "benchmarks")
MAX_MODULE_DOCSTRING_LINES = 25

HISTORY = re.compile(
    r"\bissue \d+|\bs1\d\b|\bused to\b|\bmeasured at s\d|\bsession\b", re.IGNORECASE)
DANGLING = re.compile(
    r"DESIGN section \d|\bnao_v5\.md\b|\banthropometrics\.md\b|\bur5e\.md\b|\bshared/"
    r"|\bseed 00\d\b", re.IGNORECASE)  # seed 00N: the paper text files, not in the repository
def comments_and_docstrings(source):
    """(line, text) of every comment and docstring in ``source``."""
    texts = [(token.start[0], token.string) for token in
             tokenize.generate_tokens(io.StringIO(source).readline)
             if token.type == tokenize.COMMENT]
    tree = ast.parse(source)
    for node in ast.walk(tree):
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef):
            body = node.body
            if (body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant)
                    and isinstance(body[0].value.value, str)):
                texts.append((body[0].lineno, body[0].value.value))
    return sorted(texts)


def _name(path):
    return path.relative_to(ROOT).as_posix() if path.is_relative_to(ROOT) else str(path)


def text_offences(path, pattern):
    """``path:line: match`` for each match of ``pattern`` in a comment or docstring."""
    name, offences = _name(path), []
    for line, text in comments_and_docstrings(path.read_text()):
        for offset, part in enumerate(text.splitlines()):
            offences += [f"{name}:{line + offset}: {m.group(0)!r}" for m in pattern.finditer(part)
]
    return offences


def long_module_docstring(path):
    """``path: N lines`` when the module docstring exceeds the limit, else None."""
    doc = ast.get_docstring(ast.parse(path.read_text()), clean=True)
    lines = len(doc.splitlines()) if doc else 0
    return f"{_name(path)}: {lines} lines" if lines > MAX_MODULE_DOCSTRING_LINES else None


def python_files(folders, root=ROOT):
    return [path for folder in folders for path in sorted((root / folder).rglob("*.py"))]


def folder_offences(folders, root=ROOT):
    """``{check: [offence, ...]}`` of the ``*.py`` files under ``folders`` of ``root``."""
    files = python_files(folders, root)
    return {"history": [o for path in files for o in text_offences(path, HISTORY)],
            "long": [o for path in files if (o := long_module_docstring(path))],
            "dangling": [o for path in files for o in text_offences(path, DANGLING)]}


@pytest.fixture(scope="module")
def offences():
    return {folder: folder_offences([folder]) for folder in LIBRARY_FOLDERS}


@pytest.mark.parametrize("folder", LIBRARY_FOLDERS)
def test_no_history_markers(folder, offences):
    found = offences[folder]["history"]
    assert not found, "history markers (move them to results or git):\n" + "\n".join(found)


@pytest.mark.parametrize("folder", LIBRARY_FOLDERS)
def test_module_docstrings_are_short(folder, offences):
    found = offences[folder]["long"]
    assert not found, "module docstrings over the limit:\n" + "\n".join(found)


@pytest.mark.parametrize("folder", LIBRARY_FOLDERS)
def test_no_pointers_outside_the_repository(folder, offences):
    found = offences[folder]["dangling"]
    assert not found, "pointers to text not in the repository:\n" + "\n".join(found)


def test_every_package_is_checked():
    packages = {init.parent.name for init in ROOT.glob("*/__init__.py")}
    assert packages <= set(LIBRARY_FOLDERS)


def test_the_checkers_flag_planted_markers(tmp_path):
    planted = tmp_path / "lib" / "planted.py"
    planted.parent.mkdir()
    planted.write_text('"""Module.\n\nThe gain used to be 3 (issue 12)."""\n\n'
                       "s17 = 1  # s17 label\n"
                       "def f():\n    \"\"\"See DESIGN section 4, nao_v5.md, seed 002.\"\"\"\n")
    history = text_offences(planted, HISTORY)
    assert [o.split(": ", 1)[1] for o in history] == ["'used to'", "'issue 12'", "'s17'"]
    assert history[0].startswith(f"{planted}:3:") and history[2].startswith(f"{planted}:5:")
    assert len(text_offences(planted, DANGLING)) == 3
    assert long_module_docstring(planted) is None
    found = folder_offences(["lib"], tmp_path)
    assert len(found["history"]) == 3 and len(found["dangling"]) == 3 and not found["long"]
    planted.write_text('"""' + "line\n" * (MAX_MODULE_DOCSTRING_LINES + 1) + '"""\n')
    assert long_module_docstring(planted) == f"{planted}: {MAX_MODULE_DOCSTRING_LINES + 1} lines"
    assert folder_offences(["lib"], tmp_path)["long"] == [long_module_docstring(planted)]


def test_the_checkers_pass_clean_code(tmp_path):
    clean = tmp_path / "clean.py"
    clean.write_text('"""Module that issues commands, measured at speed."""\n\n'
                     's1 = "issue 3"  # first sample\n')
    assert text_offences(clean, HISTORY) == [] and text_offences(clean, DANGLING) == []
