"""``RecognisingCoach``: the online coach that recognises the opponents' set-play model in a game.

It turns its eye on and feeds every ``see_global``, with the play mode the
referee last announced, to a :class:`~coach.opponents.watch.SetPlayRecogniser`
(what it observes and how it recognises: that module's docstring), with the
comparisons on.  Its parameters are the recogniser's
(:class:`~coach.opponents.watch.RecognitionSettings`) and ``team``,
``protocol``, ``version``, ``truth`` and ``report_at``.

Reported metrics (``agents.<coach>.<name>`` in a study): ``set_plays`` and
``set_play_times`` (the game time at each kick),
``recognised`` (the MAP model after each set play), ``posterior`` (the last
one), ``paces``; and with ``truth`` -- the model the opponents' code follows,
read only for these metrics -- ``correct`` (1 if the MAP model after ``k``
set plays is the truth, ``k = 1..max_plays``; 0 for a ``k`` not reached),
``posterior_true``, ``correct_at_K`` for each ``K`` of ``report_at``, and the
same for the four comparisons (``correct_fitted``, ``correct_fitted_at_K``,
``correct_full_pace``, ``correct_full_pace_at_K``, ``correct_still``,
``correct_still_at_K``, ``correct_blind``, ``correct_blind_at_K``).
"""

from __future__ import annotations

from typing import Any

from pydantic import Field

from coach.opponents.watch import MODEL_NAMES, RecognitionSettings, SetPlayRecogniser
from domains.soccer.params import ServerParams, split_params
from domains.soccer.teams.coach_sensing import SensingCoach
from mpades.agent import ThinkContext

__all__ = ["MODEL_NAMES", "RecognisingCoach", "RecognisingParams"]


class RecognisingParams(RecognitionSettings):
    """The coach's parameters (see the module docstring)."""

    team: str = Field(description="our team's name")
    protocol: str = "data"
    version: int = 19
    truth: str | None = Field(None, description="the opponents' true model (for the metrics only)")
    report_at: list[int] = Field([1, 3, 5, 10], description="k of the correct_at_k metrics")


class RecognisingCoach(SensingCoach):
    """Online coach: watches our set plays and recognises the opponents' movement model."""

    Params = RecognisingParams

    def __init__(self, **params: Any) -> None:
        self.p = RecognisingParams(**params)
        if self.p.truth is not None and self.p.truth not in self.p.models:
            raise ValueError(f"truth {self.p.truth!r} is not a model ({', '.join(self.p.models)})")
        settings = RecognitionSettings(**self.p.model_dump(include=set(RecognitionSettings.model_fields)))
        self.watch = SetPlayRecogniser(settings, self.p.team, compare=True)
        self.eye_sent = False
        self.posterior_true: list[float] = []

    def server_params(self, params: dict[str, Any]) -> None:
        """Keep the server's parameters (for the opponents' dynamics)."""
        self.watch.params = ServerParams(**split_params(params)[0])

    def _correct(self, recognised: list[str]) -> list[int]:
        hits = [int(r == self.p.truth) for r in recognised]
        return hits + [0] * (self.p.max_plays - len(hits))

    def report(self, ctx: ThinkContext) -> None:
        """Report the metrics (see the module docstring)."""
        w = self.watch
        ctx.metric("set_plays", len(w.plays))
        ctx.metric("set_play_times", [p.meta["time"] for p in w.plays])
        ctx.metric("recognised", w.recognised)
        ctx.metric("posterior", w.posterior)
        ctx.metric("paces", w.paces)
        if self.p.truth is None:
            return
        ctx.metric("posterior_true", self.posterior_true)
        for suffix, recognised in (("", w.recognised), ("_fitted", w.recognised_fitted),
                                   ("_full_pace", w.recognised_full),
                                   ("_still", w.recognised_still),
                                   ("_blind", w.recognised_blind)):
            correct = self._correct(recognised)
            ctx.metric(f"correct{suffix}", correct)
            for k in self.p.report_at:
                ctx.metric(f"correct{suffix}_at_{k}", correct[k - 1] if k <= len(correct) else 0)

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        seen = [msg for msg in self.sensed(sensation) if msg.get("type") == "see_global"]
        self.watch.side = self.side or self.watch.side
        observed = False
        for msg in seen:  # after the referee's messages of the same cycle
            if self.watch.see(msg, self.play_mode):
                observed = True
                if self.p.truth is not None:
                    self.posterior_true.append(self.watch.probabilities[-1][self.p.truth])
        if not self.eye_sent:
            ctx.act("(eye on)")
            self.eye_sent = True
            self.report(ctx)
        elif observed:
            self.report(ctx)
