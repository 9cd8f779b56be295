"""Run configurations: a pydantic-validated TOML file.

Example::

    domain = "bench"          # a name from `mpades domains`
    end_time = 10000          # ticks
    seed = 7                  # the root seed; every stream is spawned from it
    trace = true              # write trace.jsonl
    realtime = 1.0            # pace to the wall clock (omit or 0: as fast as possible)

    [world]                   # the domain's parameters (its Params model)
    period = 10

    [think]                   # default think-time source of every agent
    mode = "declared"         # declared | measured | replay
    ticks = 2

    [[agents]]
    name = "echo"
    type = "echo"             # a type the domain offers, or "package.module:Class"
    count = 4                 # echo-0 .. echo-3
    pending = "latest"        # queue | latest: sensations arriving while thinking
    think = { mode = "measured", cpu_scale = 1.0 }

Every error is reported as one line naming the field, e.g.
``config error: run.toml: agents[0].think.mode: Input should be 'declared',
'measured' or 'replay'``.

A config is code: ``type = "package.module:Class"`` imports and runs that
module, and ``command`` starts that program.  Run only configs you would run
as a script.

Sizes are bounded (see the ``le`` bounds below, listed in the README): a
config that asks for 10**18 agents or ticks is refused with one line rather
than running out of memory or time.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    model_serializer,
    model_validator,
)

from mpades.hosts.protocol import nests_deeper
from mpades.plugins import PluginError, load_domain, load_object


class ConfigError(ValueError):
    """A bad run configuration; ``str()`` names each wrong field, one line per error.

    ``errors`` lists them as ``{"loc": "agents[0].think.mode", "msg": ...}``
    (empty when the error is not about one field).
    """

    def __init__(self, message: str, errors: list[dict[str, str]] | None = None) -> None:
        super().__init__(message)
        self.errors = errors or []


#: Deepest nesting of tables and arrays accepted in a TOML file.
MAX_TOML_DEPTH = 64
#: Upper bounds on sizes (documented in the README's reliability section).
MAX_TICKS = 10**12
MAX_AGENTS = 100_000
MAX_SECONDS = 7 * 24 * 3600.0


class TomlError(ValueError):
    """A TOML file that cannot be read; ``str()`` says why in one line (without the path)."""


def read_toml(path: str | Path) -> dict[str, Any]:
    """Read a UTF-8 TOML file; raises :class:`TomlError` for anything unreadable.

    The one TOML reader of run configs and study files: an unreadable file,
    bytes that are not UTF-8, invalid TOML and nesting deeper than
    :data:`MAX_TOML_DEPTH` are all one-line errors, never a traceback.
    """
    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise TomlError(f"cannot read: {exc.strerror}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise TomlError(f"not UTF-8 text: byte 0x{raw[exc.start]:02x} at offset {exc.start}"
                        ) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise TomlError(f"invalid TOML: {exc}") from None
    except RecursionError:
        raise TomlError(f"invalid TOML: nested deeper than {MAX_TOML_DEPTH} levels") from None
    if nests_deeper(data, MAX_TOML_DEPTH):
        raise TomlError(f"invalid TOML: nested deeper than {MAX_TOML_DEPTH} levels")
    return data


class ThinkSpec(BaseModel):
    """How an agent's think ticks are counted."""

    model_config = ConfigDict(extra="forbid")
    mode: Literal["declared", "measured", "replay"] = "declared"
    ticks: int = Field(0, ge=0, le=MAX_TICKS, description="declared: fixed ticks per cycle")
    cpu_scale: float = Field(1.0, gt=0, le=1e6, allow_inf_nan=False,
                             description="measured: simulated per CPU second")
    trace: str | None = Field(None, description="replay: the earlier run's trace.jsonl or dir")

    @model_validator(mode="after")
    def _replay_needs_trace(self) -> ThinkSpec:
        if self.mode == "replay" and not self.trace:
            raise ValueError("replay mode needs 'trace', the earlier run's trace.jsonl")
        return self


HostKind = Literal["inprocess", "subprocess", "ray", "external"]


class HostsSpec(BaseModel):
    """Where agents think (the default for every agent) and the hosts' limits."""

    model_config = ConfigDict(extra="forbid")
    kind: HostKind = "inprocess"
    workers: int = Field(1, ge=1, le=4096,
                         description="processes (or Ray actors) agents are dealt to")
    think_budget_s: float = Field(30.0, gt=0, le=MAX_SECONDS, allow_inf_nan=False,
                                  description="wall-clock limit per think cycle")
    max_message_bytes: int = Field(1 << 20, ge=64, le=1 << 30)
    startup_timeout_s: float = Field(60.0, gt=0, le=MAX_SECONDS, allow_inf_nan=False)
    ray_address: str | None = Field(None, description="an existing Ray cluster ('auto' or host:port)")


class AgentSpec(BaseModel):
    """One agent, or ``count`` agents named ``name-0`` .. ``name-(count-1)``."""

    model_config = ConfigDict(extra="forbid")
    name: str = Field(pattern=r"^[A-Za-z0-9_.:-]+$")
    type: str = Field("", description="a domain agent type or 'module:Class' (not with command)")
    host: HostKind | None = Field(None, description="overrides [hosts] kind for this agent")
    group: str | None = Field(None, description="agents of one group share a process")
    command: list[str] | None = Field(None, description="a program speaking the protocol")
    count: int = Field(1, ge=1, le=MAX_AGENTS)
    role: str | None = None
    params: dict[str, Any] = Field(default_factory=dict)
    think: ThinkSpec | None = None
    pending: Literal["queue", "latest"] = "queue"

    @model_validator(mode="after")
    def _type_or_command(self) -> AgentSpec:
        if not self.type and not self.command:
            raise ValueError("an agent needs a 'type' (or a 'command' to run)")
        if self.command is not None and not self.command:
            raise ValueError("command must name a program")
        return self

    def names(self) -> list[str]:
        """The agent names this entry expands to."""
        if self.count == 1:
            return [self.name]
        return [f"{self.name}-{i}" for i in range(self.count)]


class RunConfig(BaseModel):
    """A whole run: domain, world parameters, agents, think time, seed, end."""

    model_config = ConfigDict(extra="forbid")
    domain: str
    end_time: int = Field(ge=0, le=MAX_TICKS)
    seed: int = Field(0, ge=0, lt=2**128)
    trace: bool = False
    realtime: float | None = Field(
        None, ge=0, le=1e6, allow_inf_nan=False,
        description="simulated time never runs ahead of the wall clock times this factor "
                    "(1.0: one simulated second per wall second); unset or 0: unpaced")
    world: dict[str, Any] = Field(default_factory=dict)
    think: ThinkSpec = Field(default_factory=ThinkSpec)
    hosts: HostsSpec = Field(default_factory=HostsSpec)
    agents: list[AgentSpec] = Field(default_factory=list)

    @model_serializer(mode="wrap")
    def _omit_unpaced(self, handler: Any) -> dict[str, Any]:
        # An unpaced config dumps as it did before pacing existed: the same trace
        # headers and the same experiment run keys.
        data = handler(self)
        if not self.realtime:
            data.pop("realtime", None)
        return data

    @model_validator(mode="after")
    def _unique_names(self) -> RunConfig:
        total = sum(spec.count for spec in self.agents)
        if total > MAX_AGENTS:
            raise ValueError(f"agents: {total} agents in all, more than the {MAX_AGENTS} allowed")
        seen: set[str] = set()
        for i, spec in enumerate(self.agents):
            for n in spec.names():
                if n in seen:
                    raise ValueError(f"agents[{i}]: agent name {n!r} is used twice")
                seen.add(n)
        return self


def _loc(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


#: At most this many errors are listed; the rest are counted.
MAX_ERRORS = 6


def validation_errors(exc: ValidationError, prefix: str = "",
                      model: type[BaseModel] | None = None) -> list[dict[str, str]]:
    """Every error as ``{"loc", "msg"}``, unknown (extra) fields first.

    An unknown field gets a suggestion when ``model`` has a field of a similar
    name (``end_tme`` -> ``end_time``), so the real cause of a follow-on
    "Field required" is in the first line.
    """
    out = []
    for err in exc.errors():
        loc = _loc(tuple(err["loc"]))
        if prefix:
            loc = f"{prefix}.{loc}" if loc else prefix
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            msg += _suggest(model, tuple(err["loc"]))
        out.append({"loc": loc, "msg": msg, "extra": err["type"] == "extra_forbidden"})
    out.sort(key=lambda e: not e["extra"])  # stable: otherwise in pydantic's order
    return [{"loc": e["loc"], "msg": e["msg"]} for e in out]


def _suggest(model: type[BaseModel] | None, loc: tuple[Any, ...]) -> str:
    """`` (did you mean 'x'?)`` for an unknown field ``loc`` of ``model``, or ``""``."""
    import difflib

    node: Any = model
    for part in loc[:-1]:
        if isinstance(part, int) or node is None:
            continue
        field = getattr(node, "model_fields", {}).get(part)
        node = _model_of(field.annotation) if field is not None else None
    fields = list(getattr(node, "model_fields", {}) or {})
    close = difflib.get_close_matches(str(loc[-1]), fields, n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _model_of(annotation: Any) -> type[BaseModel] | None:
    """The pydantic model inside ``annotation`` (``Model``, ``list[Model]``, ``Model | None``)."""
    import typing

    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        found = _model_of(arg)
        if found is not None:
            return found
    return None


def format_errors(errors: list[dict[str, str]]) -> str:
    """Errors as text: one on one line, several as an indented list (a few at most)."""
    lines = [f"{e['loc']}: {e['msg']}" if e["loc"] else e["msg"] for e in errors]
    if len(lines) == 1:
        return lines[0]
    shown = lines[:MAX_ERRORS]
    more = f"\n  (+{len(lines) - len(shown)} more)" if len(lines) > len(shown) else ""
    return f"{len(lines)} errors:\n  " + "\n  ".join(shown) + more


def format_validation_error(exc: ValidationError, prefix: str = "",
                            model: type[BaseModel] | None = None) -> str:
    """Every error of ``exc`` (unknown fields first), each naming its field."""
    return format_errors(validation_errors(exc, prefix, model))


def _config_error(source: str, exc: ValidationError, prefix: str = "",
                  model: type[BaseModel] | None = None) -> ConfigError:
    errors = validation_errors(exc, prefix, model)
    return ConfigError(f"config error: {source}: {format_errors(errors)}", errors)


def parse_config(data: dict[str, Any], source: str = "<config>") -> RunConfig:
    """Validate a config mapping; raises :class:`ConfigError` with a one-line message."""
    try:
        return RunConfig.model_validate(data)
    except ValidationError as exc:
        raise _config_error(source, exc, model=RunConfig) from None


def _is_path_type(annotation: Any) -> bool:
    import typing
    from pathlib import PurePath

    if isinstance(annotation, type) and issubclass(annotation, PurePath):
        return True
    return any(_is_path_type(a) for a in typing.get_args(annotation))


def _resolve_paths(model: Any, params: Any, base_dir: Path) -> Any:
    """``params`` with each relative path given for a ``Path`` field of ``model`` made
    relative to ``base_dir`` instead of the working directory."""
    fields = getattr(model, "model_fields", None)
    if not fields or not isinstance(params, dict):
        return params
    out = dict(params)
    for name, field in fields.items():
        value = out.get(name)
        if not _is_path_type(field.annotation):
            continue
        if isinstance(value, str) and value and not Path(value).is_absolute():
            out[name] = str(base_dir / value)
        elif isinstance(value, list):
            out[name] = [str(base_dir / v) if isinstance(v, str) and v and
                         not Path(v).is_absolute() else v for v in value]
    return out


def resolve_file_params(data: dict[str, Any], base_dir: Path) -> dict[str, Any]:
    """A raw run config whose file parameters are relative to ``base_dir`` (the config's
    directory): every relative path given for a ``Path``-typed field of the world's or
    an agent's ``Params``.  Anything that cannot be resolved yet is left for
    validation to report."""
    try:
        world_cls = load_domain(str(data.get("domain", "")))
    except (PluginError, TypeError, ValueError):
        return data
    out = dict(data)
    if "world" in out:
        out["world"] = _resolve_paths(getattr(world_cls, "Params", None), out["world"], base_dir)
    agents = out.get("agents")
    if isinstance(agents, list):
        resolved = []
        for i, spec in enumerate(agents):
            if isinstance(spec, dict) and "params" in spec and spec.get("type"):
                try:
                    cls = resolve_agent_type(world_cls, AgentSpec.model_construct(
                        type=str(spec["type"])), f"agents[{i}]")
                except ConfigError:
                    cls = None
                spec = {**spec, "params": _resolve_paths(getattr(cls, "Params", None),
                                                         spec["params"], base_dir)}
            resolved.append(spec)
        out["agents"] = resolved
    return out


def load_config(path: str | Path) -> RunConfig:
    """Read and validate a TOML run config; file parameters resolve relative to it."""
    try:
        data = read_toml(path)
    except TomlError as exc:
        raise ConfigError(f"config error: {path}: {exc}") from None
    return parse_config(resolve_file_params(data, Path(path).resolve().parent), str(path))


def resolve_world(config: RunConfig, source: str = "<config>") -> tuple[type, dict[str, Any]]:
    """The domain's world class and its validated parameters."""
    try:
        world_cls = load_domain(config.domain)
    except PluginError as exc:
        raise ConfigError(f"config error: {source}: domain: {exc}") from None
    params_model = getattr(world_cls, "Params", None)
    if params_model is None:
        return world_cls, dict(config.world)
    try:
        params = params_model.model_validate(config.world)
    except ValidationError as exc:
        raise _config_error(source, exc, "world", params_model) from None
    return world_cls, params.model_dump()


def agent_params(agent_cls: type, params: dict[str, Any], where: str) -> dict[str, Any]:
    """``params`` validated by the agent's ``Params`` model (if it declares one), as
    JSON data: what the agent is built with and sees in ``setup(ctx).params``, on
    every host.  Raises :class:`ConfigError` naming each bad field."""
    model = getattr(agent_cls, "Params", None)
    if model is None:
        return dict(params)
    try:
        return model.model_validate(params).model_dump(mode="json")
    except ValidationError as exc:
        errors = validation_errors(exc, f"{where}.params", model)
        raise ConfigError(format_errors(errors), errors) from None


def resolve_agent_type(world_cls: type, spec: AgentSpec, where: str) -> type:
    """The agent class named by ``spec.type``: a domain type or ``module:Class``."""
    known = getattr(world_cls, "agent_types", {}) or {}
    target = known.get(spec.type, spec.type)
    if isinstance(target, type):
        return target
    if ":" not in target:
        names = ", ".join(sorted(known)) or "none"
        raise ConfigError(
            f"{where}.type: unknown agent type {spec.type!r} "
            f"(the domain offers: {names}; or give 'package.module:Class')"
        )
    try:
        obj = load_object(target)
    except PluginError as exc:
        raise ConfigError(f"{where}.type: {exc}") from None
    if not isinstance(obj, type):
        raise ConfigError(f"{where}.type: {target!r} is not a class")
    return obj
