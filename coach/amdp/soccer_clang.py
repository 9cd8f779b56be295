"""A solved soccer MDP as CLang advice, packed for the coach channel.

Each advised abstract state ``ours@G{c}{r}`` becomes one rule::

    (definerule a{c}{r} direc ((and (bowner our {0}) (bpos "G{c}{r}"))
                                (do our {0} (pass "G{c'}{r'}")))))

with the regions it names defined by ``(definer "G.." (rec (pt x0 y0) (pt x1 y1)))``
in our frame (x toward the opponent goal).  The actions: ``(pass R)``,
``(dribble R)``, ``(shoot)``, ``(clear R)`` (R: where clears from there ended
most often), ``(hold)``.

:func:`advice_messages` packs the rules, most valuable first (their
:attr:`~coach.amdp.soccer.SoccerModel.gain` over the observed play), into
``(define ...)`` messages of at most the channel's ``max_length`` characters,
each followed by the ``(rule (on ...))`` that turns its rules on.  When the
channel is the bottleneck -- one define and one rule message per window in
``play_on`` -- the first window carries the advice that is worth most.
:func:`schedule` pushes messages through a real
:class:`~domains.soccer.clang.channel.CoachChannel` at the channel's pace and
returns when each is sent and heard; :func:`check_messages` parses each
message with the CLang parser and insists the channel accepts it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from coach.amdp.soccer import NOBODY, THEIRS, SoccerAbstraction, SoccerModel
from domains.soccer.clang.channel import Accepted, ChannelLimits, CoachChannel
from domains.soccer.clang.parser import parse
from domains.soccer.clang.printer import to_clang


@dataclass(frozen=True)
class Rule:
    """One piece of advice as CLang: rule id, the regions it names, its definerule token."""

    rule_id: str
    state: int
    action: str
    gain: float
    regions: tuple[int, ...]
    definerule: str


def _num(v: float) -> str:
    return f"{round(v, 4):g}"


def definer(a: SoccerAbstraction, region: int) -> str:
    """The ``(definer ...)`` token of a grid region."""
    x0, y0, x1, y1 = a.region_box(region)
    return (f'(definer "{a.region_name(region)}" (rec (pt {_num(x0)} {_num(y0)}) '
            f"(pt {_num(x1)} {_num(y1)})))")


def rule_id(a: SoccerAbstraction, region: int) -> str:
    """The rule identifier for advice in ``ours@region``: ``a`` + the region's digits."""
    return "a" + a.region_name(region)[1:]


def _clear_target(model: SoccerModel, state: int, action: int) -> int:
    a = model.abstraction
    row = model.mdp.T[action, state, : 3 * a.n_regions].reshape(a.n_regions, 3)
    return int(np.argmax(row[:, NOBODY] + row[:, THEIRS]))


def rules(model: SoccerModel) -> list[Rule]:
    """The model's advice as rules, best gain first."""
    a = model.abstraction
    by_name = {a.region_name(g): g for g in range(a.n_regions)}
    out = []
    for state, action, gain in model.advised():
        here = a.region_of_state(state)
        verb, _, target = action.partition(" ")
        regions = [here]
        if verb in ("pass", "dribble"):
            regions.append(by_name[target])
            act = f'({verb} "{target}")'
        elif verb == "clear":
            g = _clear_target(model, state, model.mdp.action_labels.index(action))
            regions.append(g)
            act = f'(clear "{a.region_name(g)}")'
        else:
            act = f"({verb})"
        rid = rule_id(a, here)
        token = (f"(definerule {rid} direc ((and (bowner our {{0}}) "
                 f'(bpos "{a.region_name(here)}")) (do our {{0}} {act})))')
        out.append(Rule(rid, state, action, gain, tuple(dict.fromkeys(regions)), token))
    return out


def _canonical(text: str) -> str:
    return to_clang(parse(text))


def advice_messages(model: SoccerModel, limits: ChannelLimits | None = None, *,
                    max_rules: int | None = None, min_gain: float = 0.0,
                    defined: set[int] | None = None) -> list[str]:
    """The CLang messages that give ``model``'s advice: ``(define ...)`` then
    ``(rule (on ...))``, repeated while advice is left, best gain first.

    Rules with a gain of at most ``min_gain`` are left out, and all past the first
    ``max_rules``.  ``defined`` -- regions the players already know (updated in place) --
    are not defined again.
    """
    chosen = [r for r in rules(model) if r.gain > min_gain][:max_rules]
    return pack_messages(model.abstraction, chosen, limits, defined=defined)


def _idlist(ids: Sequence[str]) -> str:
    return ids[0] if len(ids) == 1 else f"({' '.join(ids)})"


def pack_messages(a: SoccerAbstraction, chosen: Sequence[Rule],
                  limits: ChannelLimits | None = None, *, defined: set[int] | None = None,
                  off: Sequence[str] = ()) -> list[str]:
    """``chosen`` rules, in order, as ``(define ...)`` messages of at most ``max_length``
    characters, each followed by the ``(rule (on ...))`` of its rules; rule ids in ``off``
    are turned off by the first rule message (or by one of their own if nothing is chosen).
    """
    limit = (limits or ChannelLimits()).max_length
    known = defined if defined is not None else set()
    pending = list(chosen)
    out: list[str] = []
    off_part = f" (off {_idlist(off)})" if off else ""
    while pending:
        tokens: list[str] = []
        ids: list[str] = []
        fresh: set[int] = set()
        length = len("(define )")
        while pending:
            r = pending[0]
            new = [g for g in r.regions if g not in known and g not in fresh]
            extra = [definer(a, g) for g in new] + [r.definerule]
            cost = sum(len(t) + 1 for t in extra)
            if length + cost > limit:
                if not tokens:
                    raise ValueError(f"rule {r.rule_id} alone is longer than {limit} characters")
                break
            tokens += extra
            ids.append(r.rule_id)
            fresh.update(new)
            length += cost
            pending.pop(0)
        known |= fresh
        out.append(_canonical("(define " + " ".join(tokens) + ")"))
        out.append(_canonical(f"(rule (on {_idlist(ids)}){off_part})"))
        off_part = ""
    if off_part:
        out.append(_canonical(f"(rule{off_part})"))
    return out


@dataclass(frozen=True)
class Sent:
    """A message as the channel took it: sent at ``cycle``, heard at ``heard``."""

    cycle: int
    heard: int
    text: str


def schedule(messages: Sequence[str], limits: ChannelLimits | None = None, *, start: int = 1,
             play_mode: str = "play_on") -> list[Sent]:
    """Send ``messages`` in order through a :class:`CoachChannel` at the earliest cycles it
    takes them (from ``start``, the play mode staying ``play_on`` or whatever is given).

    Raises ``ValueError`` for a message the channel refuses for any reason but its window's
    allowance being used up (too long, a name too long, not CLang).
    """
    channel = CoachChannel(limits)
    limits = channel.limits
    cycle, out = start, []
    for text in messages:
        for _ in range(len(messages) + 2):
            verdict = channel.submit(cycle, play_mode, text)
            if isinstance(verdict, Accepted):
                out.append(Sent(cycle, verdict.delivery, text))
                break
            if not verdict.reason.startswith("said_too_many_"):
                raise ValueError(f"the coach channel refuses {text[:60]!r}...: {verdict.reason} "
                                 f"({verdict.detail})")
            window = channel.window_index(cycle) + 1
            cycle = limits.window_start + window * limits.window
        else:  # pragma: no cover - a window always refills
            raise ValueError(f"the channel never takes {text[:60]!r}")
    return out


def check_messages(messages: Sequence[str], limits: ChannelLimits | None = None) -> list[Sent]:
    """Parse every message with the CLang parser (``ClangSyntaxError`` if one is not CLang),
    then :func:`schedule` them: each must be accepted by the channel's own rules."""
    for text in messages:
        parse(text)
    return schedule(messages, limits)


__all__ = ["Rule", "Sent", "advice_messages", "pack_messages", "check_messages", "definer",
           "rule_id", "rules", "schedule"]
