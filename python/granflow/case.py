"""Case files: load, read and change keys, save.

A Case holds the YAML text of a case. Setting a key edits that text the way
`granflow run CASE --set KEY=VALUE` does (the value replaces the key's value where it stands; a
missing key is added at the end of its section, with the sections it needs), and the edited case
is checked at once by the same parser as the command line: a bad key or value raises CaseError
with the command line's message, and the case is left as it was.
"""

import os
import re

import yaml

import _granflow

from .yaml_values import to_yaml

_STEP = re.compile(r"([^.\[\]]+)|\[(\d+)\]")


class CaseError(ValueError):
    """A case the parser refuses. `str(error)` is the command line's message,
    "<file>:<line>: <key>: <problem>"; the parts are attributes."""

    def __init__(self, message, file="", line=0, key="", problem=""):
        super().__init__(message)
        self.file, self.line, self.key, self.problem = file, line, key, problem

    @classmethod
    def _from_parts(cls, parts):
        return cls(*parts)


def _raise_if_error(parts):
    if parts is not None:
        raise CaseError._from_parts(parts)


def _split_key(key):
    steps, position = [], 0
    for match in _STEP.finditer(key):
        steps.append(int(match.group(2)) if match.group(2) is not None else match.group(1))
        position = match.end()
        if position < len(key) and key[position] == ".":
            position += 1
    return steps


class Case:
    """A granflow case: its YAML text, where it came from, and the overrides applied to it."""

    def __init__(self, text, source="<string>"):
        _raise_if_error(_granflow.check_case(text, source))
        self._text = text
        self._source = source
        self._overrides = []

    @classmethod
    def load(cls, path):
        """Reads and checks a case file. Raises CaseError (a missing file too)."""
        path = os.fspath(path)
        try:
            with open(path, encoding="utf-8") as stream:
                text = stream.read()
        except OSError as error:
            raise CaseError(f"{path}:0: cannot open the case file ({error.strerror})", path) from None
        return cls(text, path)

    @property
    def text(self):
        """The case's YAML text, overrides applied."""
        return self._text

    @property
    def path(self):
        """The file it was loaded from (relative paths in the case are read from its folder),
        or None for a case made from text."""
        return None if self._source == "<string>" else self._source

    @property
    def source(self):
        return self._source

    @property
    def overrides(self):
        """The overrides applied since loading, as "KEY=VALUE" (what --set would take)."""
        return list(self._overrides)

    @property
    def name(self):
        return self["name"]

    def __getitem__(self, key):
        """The value at a dotted key ("materials.grains.mu_s", "grid.cells[0]") as written in
        the case; KeyError where the case does not set it (the parser's default applies)."""
        node = yaml.safe_load(self._text)
        for step in _split_key(key):
            try:
                node = node[step]
            except (KeyError, IndexError, TypeError):
                raise KeyError(f"{key}: not set in the case {self._source}") from None
        return node

    def __contains__(self, key):
        try:
            self[key]
        except KeyError:
            return False
        return True

    def __setitem__(self, key, value):
        self.set(key, value)

    def set(self, key, value):
        """Sets one key (value: a Python value, see to_yaml) and checks the whole case."""
        text = to_yaml(value)
        edited, error = _granflow.apply_override(self._text, key, text, self._source)
        _raise_if_error(error)
        _raise_if_error(_granflow.check_case(edited, self._source))
        self._text = edited
        self._overrides.append(f"{key}={text}")

    def copy(self):
        other = Case.__new__(Case)
        other._text, other._source, other._overrides = self._text, self._source, list(self._overrides)
        return other

    def save(self, path, overwrite=False):
        """Writes the case's text to `path`. An existing file is kept unless overwrite=True."""
        path = os.fspath(path)
        if os.path.exists(path) and not overwrite:
            raise FileExistsError(f"{path}: exists; pass overwrite=True to replace it")
        with open(path, "w", encoding="utf-8") as stream:
            stream.write(self._text)

    def __repr__(self):
        extra = f", {len(self._overrides)} override(s)" if self._overrides else ""
        return f"<granflow.Case {self._source}{extra}>"
