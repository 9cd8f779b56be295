"""Discovery of plugins through entry points.

Two groups are read:

* ``mpades.domains`` -- each entry point names a :class:`mpades.WorldModel`
  subclass; the entry point's name is the domain name used in run configs.
* ``mpades.commands`` -- each entry point names a callable
  ``register(subparsers) -> None`` that adds one sub-command to the ``mpades``
  command line (``subparsers`` is the object returned by
  :meth:`argparse.ArgumentParser.add_subparsers`).  The sub-command's parser
  must ``set_defaults(func=handler)``; ``handler(args) -> int`` returns the
  exit code.
* ``mpades.benches`` -- like commands, but ``register(subparsers)`` adds a
  benchmark under ``mpades bench`` (e.g. a domain's own workload).

The kernel imports no domain: everything beyond its own commands and the
benchmark world arrives through these groups.
"""

from __future__ import annotations

import importlib
from importlib.metadata import EntryPoint, entry_points
from typing import Any

DOMAIN_GROUP = "mpades.domains"
COMMAND_GROUP = "mpades.commands"
BENCH_GROUP = "mpades.benches"


class PluginError(Exception):
    """A plugin could not be found or loaded."""


def _group(name: str) -> dict[str, EntryPoint]:
    return {ep.name: ep for ep in sorted(entry_points(group=name), key=lambda e: e.name)}


def domain_entry_points() -> dict[str, EntryPoint]:
    """Installed domains by name, in name order (not loaded)."""
    return _group(DOMAIN_GROUP)


def command_entry_points() -> dict[str, EntryPoint]:
    """Installed command plugins by name, in name order (not loaded)."""
    return _group(COMMAND_GROUP)


def bench_entry_points() -> dict[str, EntryPoint]:
    """Installed benchmark plugins by name, in name order (not loaded)."""
    return _group(BENCH_GROUP)


def load_object(target: str) -> Any:
    """Import ``"package.module:attr"`` and return the attribute."""
    module_name, _, attr = target.partition(":")
    try:
        obj: Any = importlib.import_module(module_name)
        for part in attr.split("."):
            obj = getattr(obj, part)
    except (ImportError, AttributeError) as exc:
        raise PluginError(f"cannot load {target!r}: {exc}") from None
    return obj


def load_domain(name: str) -> type[Any]:
    """Load the world-model class of domain ``name``.

    ``name`` is a registered domain name, or an import path
    ``"package.module:Class"`` for a world that is not (yet) packaged.
    Raises :class:`PluginError` naming the installed domains when ``name`` is
    unknown, or the import error when the plugin is broken.
    """
    if ":" in name:
        return load_object(name)
    eps = domain_entry_points()
    if name not in eps:
        known = ", ".join(eps) or "none"
        raise PluginError(f"unknown domain {name!r} (installed: {known})")
    try:
        return eps[name].load()
    except Exception as exc:  # a broken plugin must not take the CLI down with a traceback
        raise PluginError(f"domain {name!r} failed to load: {type(exc).__name__}: {exc}") from exc
