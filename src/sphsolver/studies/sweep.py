"""Sweep axes declared once: case names, patterns, commands and checks from one table.

The table is ``sphsolver/studies/mixer_axes.yaml`` (its format is in the file's
header and in ``AXIS_SCHEMA``); a workflow config may add axes
(``extra_axes``).  Everything that depends on the set of axes is derived
here, so that adding one is an entry in the table and nothing else:

* :func:`build_cases`: the cases of a sweep, by name (circular-co-re3.94-n3100);
  a sweep is one block (axis -> values, every combination) or a list of
  blocks, whose cases are joined (designs that are not a full product);
* :func:`case_pattern`: the regular expression of those names (the Snakemake
  wildcard constraint);
* :func:`command_args`: the run_case.py options of one case;
* :func:`check_sweep`: one-line messages for unknown axes and bad values;
* :func:`paired_axes`: the parameters a case shares with its reference.

No Numba and no solver imports: the workflow reads this module while it plans.
"""

import itertools
import math
import re
from dataclasses import dataclass
from pathlib import Path

import jsonschema
import yaml

from ..errors import UserError

AXES_FILE = Path(__file__).resolve().parent / "mixer_axes.yaml"

AXIS_SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "required": ["name", "option", "type", "code", "in_name", "role", "help"],
    "properties": {
        "name": {"type": "string", "pattern": r"^[a-z][a-z0-9_]*$"},
        "option": {"type": "string", "pattern": r"^--[a-z][a-z0-9-]*$"},
        "type": {"enum": ["string", "number", "integer"]},
        "allowed": {"oneOf": [
            {"type": "array", "minItems": 1},
            {"type": "object", "additionalProperties": False, "required": ["registry"],
             "properties": {"registry": {"type": "string"}}}]},
        "minimum": {"type": "number"},
        "maximum": {"type": "number"},
        "exclusive_minimum": {"type": "boolean"},
        "exclusive_maximum": {"type": "boolean"},
        "code": {"type": "string", "pattern": r"^[a-z]*$"},
        "in_name": {"enum": ["always", "swept"]},
        "role": {"enum": ["compared", "paired"]},
        "required": {"type": "boolean"},
        "default": {},
        "help": {"type": "string"},
    },
}


def _registry(name):
    """Allowed values that live in the code: schemes, shifting forms, the mixer's shapes and senses."""
    if name == "schemes":
        from ..numerics.options import SCHEMES
        return tuple(SCHEMES)
    if name == "shifting_forms":
        from ..numerics.options import SHIFTING_FORMS
        return tuple(SHIFTING_FORMS)
    if name in ("geometries", "rotations", "blade_phases", "outlines"):
        from ..scenes import mixer
        return {"geometries": mixer.GEOMETRIES, "rotations": mixer.ROTATIONS,
                "blade_phases": tuple(mixer.BLADE_PHASES), "outlines": mixer.OUTLINES}[name]
    if name == "transports":
        from ..numerics.options import TRANSPORTS
        return tuple(TRANSPORTS)
    if name == "viscous":
        from ..numerics.options import VISCOUS
        return tuple(VISCOUS)
    raise UserError(f"allowed.registry: {name!r} is not a registry; allowed: "
                    f"{', '.join(REGISTRIES)}")


REGISTRIES = ("schemes", "shifting_forms", "geometries", "rotations", "blade_phases",
              "outlines", "transports", "viscous")
_VALUE = {"string": r"[a-z][a-z0-9_]*", "integer": r"\d+", "number": r"\d+(?:\.\d+)?(?:e-?\d+)?"}


def fmt(value):
    """Short, stable text for a number in a file name (3.94, 0.25, 6200, 1e-05)."""
    return f"{value:g}" if isinstance(value, float) else str(value)


@dataclass(frozen=True)
class Axis:
    name: str
    option: str
    type: str
    code: str
    in_name: str
    role: str
    help: str
    allowed: tuple = None
    minimum: float = None
    maximum: float = None
    exclusive_minimum: bool = False
    exclusive_maximum: bool = False
    required: bool = False
    default: object = None

    def allowed_text(self):
        if self.allowed is not None:
            return ", ".join(map(str, self.allowed))
        kind = "an integer" if self.type == "integer" else "a number"
        lo, hi = self.minimum, self.maximum
        if lo is not None and hi is not None:
            return (f"{kind} in {'(' if self.exclusive_minimum else '['}{lo:g}, "
                    f"{hi:g}{')' if self.exclusive_maximum else ']'}")
        if lo is not None:
            return f"{kind} {'>' if self.exclusive_minimum else '>='} {lo:g}"
        if hi is not None:
            return f"{kind} {'<' if self.exclusive_maximum else '<='} {hi:g}"
        return kind

    def ok(self, value):
        """Does ``value`` belong to the axis (type, allowed values, range)?"""
        if self.type == "string":
            return isinstance(value, str) and (self.allowed is None or value in self.allowed)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return False
        if self.type == "integer" and not float(value).is_integer():
            return False
        if not math.isfinite(value) or (self.allowed is not None and value not in self.allowed):
            return False
        if self.minimum is not None and (value <= self.minimum if self.exclusive_minimum
                                         else value < self.minimum):
            return False
        if self.maximum is not None and (value >= self.maximum if self.exclusive_maximum
                                         else value > self.maximum):
            return False
        return True

    def pattern(self):
        """Regex of this axis' part of a case name."""
        if self.allowed is not None and self.type == "string":
            values = "|".join(re.escape(str(v)) for v in self.allowed)
        else:
            values = _VALUE[self.type]
        return f"{re.escape(self.code)}(?:{values})"

    def label(self, value):
        """This axis' part of a case name: code + value."""
        return f"{self.code}{fmt(value)}"


def _axis(d, where):
    try:
        jsonschema.validate(d, AXIS_SCHEMA)
    except jsonschema.ValidationError as err:
        key = ".".join(map(str, err.absolute_path))
        raise UserError(f"{where}{'.' + key if key else ''}: {err.message}") from None
    d = dict(d)
    if isinstance(d.get("allowed"), dict):
        d["allowed"] = tuple(_registry(d["allowed"]["registry"]))
    elif d.get("allowed") is not None:
        d["allowed"] = tuple(d["allowed"])
    return Axis(**d)


def load_axes(extra=(), path=AXES_FILE):
    """The axes of the table at ``path`` followed by ``extra`` (dicts of the same keys)."""
    with open(path, encoding="utf-8") as f:
        table = yaml.safe_load(f)
    declared = [(d, f"{Path(path).name}: axes[{i}]") for i, d in enumerate(table["axes"])]
    declared += [(d, f"extra_axes[{i}]") for i, d in enumerate(extra or ())]
    axes = [_axis(d, where) for d, where in declared]
    for attr in ("name", "option"):
        seen = [getattr(a, attr) for a in axes]
        twice = sorted({v for v in seen if seen.count(v) > 1})
        if twice:
            raise UserError(f"axes: {attr} {twice[0]!r} is declared twice")
    swept_codes = [a.code for a in axes if a.in_name == "swept" and a.type != "string"]
    twice = sorted({c for c in swept_codes if swept_codes.count(c) > 1})
    if twice:
        raise UserError(f"axes: code {twice[0]!r} is used by two axes; case names would clash")
    return axes


def paired_axes(axes):
    """Names of the axes a case shares with its reference (all but the compared ones)."""
    return [a.name for a in axes if a.role == "paired"]


def coerce(values, axis):
    """Numbers given as text (``snakemake --config`` passes nested values as strings)."""
    if axis.type == "string" or not isinstance(values, list):
        return values
    out = []
    for v in values:
        if isinstance(v, str):
            try:
                v = int(v) if axis.type == "integer" else float(v)
            except ValueError:
                pass   # not a number: check_sweep names it with the allowed values
        out.append(v)
    return out


def blocks(sweep):
    """The sweep as a list of blocks (axis -> values): a mapping is one block."""
    return list(sweep) if isinstance(sweep, (list, tuple)) else [sweep]


def check_sweep(sweep, axes):
    """Messages (one line each) for unknown axes and values outside an axis.

    ``sweep``: one block or a list of blocks; a message names the block
    (``sweep[1].re``) when there are several.
    """
    parts = blocks(sweep)
    if not parts:
        return ["sweep: an empty list is not allowed; allowed: a mapping axis -> list of "
                "values, or a non-empty list of such mappings"]
    errors = []
    for i, block in enumerate(parts):
        where = "sweep" if len(parts) == 1 else f"sweep[{i}]"
        if not isinstance(block, dict):
            errors.append(f"{where}: {block!r} is not allowed; allowed: a mapping axis -> "
                          "list of values")
            continue
        errors += _check_block(block, axes, where)
    return errors


def _check_block(sweep, axes, where):
    names = [a.name for a in axes]
    errors = [f"{where}.{k}: unknown axis; allowed: {', '.join(names)}"
              for k in sweep if k not in names]
    for a in axes:
        values = coerce(sweep.get(a.name), a)
        if values is None:
            continue
        if not isinstance(values, list) or not values:
            errors.append(f"{where}.{a.name}: {values!r} is not allowed; allowed: a non-empty "
                          f"list of values, each {a.allowed_text()}")
            continue
        bad = [v for v in values if not a.ok(v)]
        if bad:
            errors.append(f"{where}.{a.name}: {bad[0]!r} is not allowed; allowed: "
                          f"{a.allowed_text()}")
        if len(set(map(str, values))) != len(values):
            errors.append(f"{where}.{a.name}: a value is listed twice")
    return errors


def sweep_values(sweep, axes, defaults, where="sweep"):
    """Axis -> list of values: the sweep's, else [the study default], else [the axis default].

    For a list of blocks: a list of such mappings, one per block.
    """
    if isinstance(sweep, (list, tuple)):
        return [sweep_values(b, axes, defaults, f"sweep[{i}]" if len(sweep) > 1 else "sweep")
                for i, b in enumerate(sweep)]
    out = {}
    for a in axes:
        if sweep.get(a.name):
            out[a.name] = list(coerce(sweep[a.name], a))
        elif a.name in defaults:
            out[a.name] = [defaults[a.name]]
        elif a.default is not None:
            out[a.name] = [a.default]
        else:
            raise UserError(f"{where}.{a.name}: no value given and the axis has no default; "
                            f"allowed: a list of values, each {a.allowed_text()}")
    return out


def case_name(params, axes, swept):
    """<geometry>-<rotation>-re<Re>[-<code><value> for each swept axis]."""
    return "-".join(a.label(params[a.name]) for a in axes
                    if a.in_name == "always" or a.name in swept)


def swept_axes(values, axes):
    """Names of the axes that take more than one value anywhere in the sweep (1 == 1.0)."""
    def key(v):
        return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else v
    parts = blocks(values)
    return {a.name for a in axes if len({key(v) for b in parts for v in b[a.name]}) > 1}


def build_cases(values, axes, max_particles=0):
    """All cases of a sweep: name -> {axis: value}.

    ``values``: axis -> list (:func:`sweep_values`), or a list of them (blocks,
    whose cases are joined).  An axis that takes more than one value anywhere
    in the sweep is encoded in the names.  Above ``max_particles`` (0: no
    limit) only the first value of every other paired axis of a block runs
    (the fine levels of a resolution ladder).
    """
    parts = blocks(values)
    names = [a.name for a in axes]
    swept = swept_axes(parts, axes)
    cases = {}
    for block in parts:
        first = {n: block[n][0] for n in names}
        for combo in itertools.product(*(block[n] for n in names)):
            params = dict(zip(names, combo))
            if max_particles and params.get("particles", 0) > max_particles and any(
                    params[a.name] != first[a.name] for a in axes
                    if a.role == "paired" and a.name not in ("re", "particles")):
                continue
            cases[case_name(params, axes, swept)] = params
    return cases


def case_pattern(axes):
    """Regex matching every case name these axes can make."""
    parts = []
    for a in axes:
        part = a.pattern()
        parts.append(part if a.in_name == "always" else f"(?:-{part})?")
    head = "-".join(p for p, a in zip(parts, axes) if a.in_name == "always")
    return head + "".join(p for p, a in zip(parts, axes) if a.in_name != "always")


def command_args(params, axes):
    """The run_case.py options of one case: '--geometry twin --rotation co --re 3.94 ...'."""
    return " ".join(f"{a.option} {fmt(params[a.name])}" for a in axes if a.name in params)
