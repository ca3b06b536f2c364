"""Python values as one-line YAML, the text of `--set KEY=VALUE` and of Case item assignment."""

import json
import math
import re

import numpy as np

_PLAIN_WORD = re.compile(r"^[A-Za-z_][A-Za-z0-9_.\-/]*$")
# Plain words YAML 1.1 (yaml-cpp, PyYAML) reads as booleans or null: quoted to stay strings.
_YAML_WORDS = {"true", "false", "yes", "no", "on", "off", "y", "n", "null", "~"}


def to_yaml(value):
    """One-line YAML text for `value`: ints as str(int), floats as repr(float) (the shortest text
    that reads back as the same double), bools as true/false, None as null, strings plain where
    YAML keeps them strings and double-quoted otherwise, lists, tuples and arrays as [a, b],
    dicts as {k: v}. NumPy scalars count as the Python ones. Raises ValueError for NaN and
    infinities (no case value may be one) and TypeError for other types."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        number = float(value)
        if not math.isfinite(number):
            raise ValueError(f"{value!r}: case values must be finite numbers")
        return repr(number)
    if isinstance(value, str):
        if _PLAIN_WORD.match(value) and value.lower() not in _YAML_WORDS:
            return value
        return json.dumps(value)  # a JSON string is a YAML double-quoted scalar
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {to_yaml(v)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(to_yaml(v) for v in list(value)) + "]"
    raise TypeError(f"{value!r} ({type(value).__name__}): cannot be written as a case value")
