"""Running the YoWASP tools: where their launchers are, which versions are installed, and one
run with a time limit whose failure is a one-line :class:`ToolError` naming the log.

The WebAssembly tools see only their working directory and below, so every run happens in
the folder that holds its files, with relative paths.
"""

import importlib.metadata
import json
import os
import re
import subprocess

from tangent_unit.models.errors import ToolError
from tangent_unit.rtl import find_tool

__all__ = ["ToolError", "path_safe", "launcher", "run_tool", "package_versions", "TOOL_TIMEOUT_S",
           "read_json", "read_text"]

#: The longest one tool run may take (the largest preset places and routes in under a minute).
TOOL_TIMEOUT_S = 900


def path_safe(name, most=40):
    """``name`` (a configuration's, free text) as part of a file name: every character but
    letters, digits, ``.``, ``_`` and ``-`` replaced by ``_``, at most ``most`` long."""
    return re.sub(r"[^A-Za-z0-9._-]", "_", str(name))[:most] or "_"


def launcher(name):
    """The path of the launcher ``name`` beside this Python, or on PATH
    (:func:`rtl.find_tool`; :class:`ToolError` where it is not installed)."""
    return find_tool(name)


def package_versions(packages):
    """``{distribution: version}``, ``"not installed"`` for a missing one (no tool runs)."""
    versions = {}
    for name in packages:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def run_tool(name, args, *, cwd, log, timeout=TOOL_TIMEOUT_S):
    """Run the launcher ``name`` with ``args`` in ``cwd``; its log file is ``cwd/log``
    (the tool is expected to write it, as ``-l log``; its own output is appended).

    Returns
    -------
    int, the exit status (a nonzero one is the caller's to judge: nextpnr exits 1 where the
    design does not fit)

    Raises
    ------
    ToolError
        The tool is missing, could not start or ran past ``timeout`` seconds.
    """
    path = launcher(name)
    log_path = os.path.join(cwd, log)
    try:
        done = subprocess.run([path, *args], cwd=cwd, capture_output=True, text=True,
                              timeout=timeout, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        raise ToolError(f"{name} ran past {timeout} s; see {log_path}") from None
    except OSError as error:
        raise ToolError(f"{name} could not start: {error.strerror}") from None
    with open(os.path.join(cwd, f"{log}.out"), "w", encoding="utf-8") as file:
        file.write(done.stdout + done.stderr)
    return done.returncode


def read_json(path):
    """A tool's JSON output file."""
    with open(path, encoding="utf-8") as file:
        return json.load(file)


def read_text(path):
    """A tool's log, or "" where it wrote none (undecodable bytes replaced)."""
    try:
        with open(path, encoding="utf-8", errors="replace") as file:
            return file.read()
    except OSError:
        return ""
