"""Server and player parameters under the reference server's own names and defaults.

The tables in ``data/`` list every ``server_param`` (204) and ``player_param``
(29) of rcssserver 19 with the protocol version that introduced it and its
default, as read from the server's source (``src/serverparam.cpp``,
``src/playerparam.cpp``).  :class:`ServerParams` and :class:`PlayerParams`
are pydantic models built from those tables, so a name is valid exactly when
the server knows it, and a value is checked against the type of its default
(``bool`` for ``true``/``false``, ``int``, ``float`` or ``str``).

:func:`parse_assignments` turns command-line ``--set name=value`` strings
into a dict, with one-line errors naming the bad assignment.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from importlib import resources
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, create_model


@dataclass(frozen=True)
class ParamSpec:
    """One parameter of the reference server: name, introducing protocol version, default."""

    name: str
    version: int
    default: bool | int | float | str

    @property
    def kind(self) -> type:
        return type(self.default)


def _parse_default(text: str) -> bool | int | float | str:
    if text in ("true", "false"):
        return text == "true"
    if text.startswith('"'):
        return text[1 : text.index('"', 1)]
    if re.fullmatch(r"[-+]?\d+", text):
        return int(text)
    return float(text)


def _read_table(filename: str, server: bool) -> tuple[ParamSpec, ...]:
    text = resources.files("domains.soccer").joinpath("data", filename).read_text("utf-8")
    specs = []
    for line in text.splitlines():
        if not line.strip():
            continue
        if server:
            # name  vN  M_member  = default  [SOURCE] (note)
            m = re.match(r"(\S+)\s+v(\d+)\s+\S+\s+=\s+(\"[^\"]*\"|\S+)", line)
        else:
            m = re.match(r"(\S+)\s+v(\d+)\s+(\S+)", line)
        if m is None:
            raise ValueError(f"domains/soccer/data/{filename}: cannot read line {line!r}")
        specs.append(ParamSpec(m.group(1), int(m.group(2)), _parse_default(m.group(3))))
    return tuple(specs)


SERVER_PARAM_SPECS: tuple[ParamSpec, ...] = _read_table("server_params.txt", server=True)
PLAYER_PARAM_SPECS: tuple[ParamSpec, ...] = _read_table("player_params.txt", server=False)


class _ParamsBase(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", strict=False)

    def changed(self, **values: Any) -> _ParamsBase:
        """A copy with ``values`` changed, validated like the constructor."""
        return type(self).model_validate({**self.model_dump(), **values})

    def __hash__(self) -> int:  # frozen models of plain values: hash by content
        return hash(tuple(self.model_dump().items()))


def _field_type(spec: ParamSpec) -> Any:
    # int parameters accept only ints, float parameters ints or floats, bools only bools.
    return {bool: bool, int: int, float: float, str: str}[spec.kind]


def _build(name: str, specs: tuple[ParamSpec, ...], doc: str) -> type[_ParamsBase]:
    fields = {
        s.name: (_field_type(s), Field(default=s.default, description=f"protocol v{s.version}"))
        for s in specs
    }
    model = create_model(name, __base__=_ParamsBase, __module__=__name__, **fields)
    model.__doc__ = doc
    return model


ServerParams = _build(
    "ServerParams",
    SERVER_PARAM_SPECS,
    "Every ``server_param`` of rcssserver 19, with the server's default (see ``data/server_params.txt``).",
)
PlayerParams = _build(
    "PlayerParams",
    PLAYER_PARAM_SPECS,
    "Every ``player_param`` of rcssserver 19 (heterogeneous player generation), with its default.",
)

SERVER_PARAM_NAMES = frozenset(s.name for s in SERVER_PARAM_SPECS)
PLAYER_PARAM_NAMES = frozenset(s.name for s in PLAYER_PARAM_SPECS)


class ParamError(ValueError):
    """A parameter name or value the server would not accept; the message is one line."""


def _suggest(name: str) -> str:
    close = difflib.get_close_matches(name, sorted(SERVER_PARAM_NAMES | PLAYER_PARAM_NAMES), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _coerce(text: str, spec: ParamSpec) -> Any:
    """A ``--set`` value as the type of the parameter's default."""
    if spec.kind is bool:
        low = text.lower()
        if low in ("1", "true", "on", "yes"):
            return True
        if low in ("0", "false", "off", "no"):
            return False
        raise ParamError(f"{spec.name}={text}: expected a boolean (true/false/1/0)")
    if spec.kind is int:
        try:
            return int(text)
        except ValueError:
            raise ParamError(f"{spec.name}={text}: expected an integer") from None
    if spec.kind is float:
        try:
            value = float(text)
        except ValueError:
            raise ParamError(f"{spec.name}={text}: expected a number") from None
        if value != value or value in (float("inf"), float("-inf")):
            raise ParamError(f"{spec.name}={text}: expected a finite number")
        return value
    return text[1:-1] if len(text) >= 2 and text[0] == text[-1] == '"' else text


_SPECS = {s.name: s for s in SERVER_PARAM_SPECS + PLAYER_PARAM_SPECS}


def parse_assignments(assignments: Iterable[str]) -> dict[str, Any]:
    """``["ball_decay=0.94", "player_rand=0"]`` -> ``{"ball_decay": 0.94, "player_rand": 0.0}``.

    Names are server or player parameter names (or any other name listed in
    ``extra``-free form by the caller); raises :class:`ParamError` with one
    line naming the assignment that is wrong.
    """
    out: dict[str, Any] = {}
    for item in assignments:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ParamError(f"--set {item!r}: expected NAME=VALUE")
        spec = _SPECS.get(name)
        if spec is None:
            raise ParamError(f"--set {item!r}: unknown parameter {name!r}{_suggest(name)}")
        out[name] = _coerce(text.strip(), spec)
    return out


def split_params(values: Mapping[str, Any]) -> tuple[dict[str, Any], dict[str, Any], dict[str, Any]]:
    """Split a flat mapping into (server params, player params, anything else)."""
    server, player, other = {}, {}, {}
    for key, value in values.items():
        if key in SERVER_PARAM_NAMES:
            server[key] = value
        elif key in PLAYER_PARAM_NAMES:
            player[key] = value
        else:
            other[key] = value
    return server, player, other


def validation_message(exc: ValidationError, where: str) -> str:
    """One line for a pydantic error on parameters: ``where: name: problem``."""
    first = exc.errors()[0]
    loc = ".".join(str(p) for p in first["loc"]) or "?"
    extra = f" (+{exc.error_count() - 1} more)" if exc.error_count() > 1 else ""
    hint = _suggest(loc) if first["type"] == "extra_forbidden" else ""
    return f"{where}: {loc}: {first['msg']}{hint}{extra}"
