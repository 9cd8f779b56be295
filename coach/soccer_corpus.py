"""Learning games for the soccer coach: played on demand, kept in a cache.

A study's coach learns from "the first k games of a corpus": :class:`Corpus` says which
games those are -- ``team`` (left, uncoached) against ``opponents[i % len(opponents)]``
with seed ``first_seed + i``, halves of ``half_cycles`` cycles, no extra time -- and
:func:`corpus_logs` returns their ``.rcg`` logs, playing each missing game first.

Each game is deterministic (declared think time, one seed), so the cache only saves time:
a run's result is the same whether its learning games were played now or read back.  The
cache is ``$MPADES_CACHE/soccer_corpus`` (default ``~/.cache/mpades``), one folder per
corpus and mpades version (delete it to play the games again).  Runs that need the same
games at once share the work: a game is played by whichever run locks it first; the
others wait for it.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
import tempfile
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field

import mpades

#: the four opponents of the study, in turn
OPPONENTS = ("short_pass", "long_ball", "dribblers", "pressing")


class Corpus(BaseModel):
    """Which learning games (module docstring); ``games`` says how many are used."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    games: int = Field(1, ge=0, le=10_000, description="the first this many games")
    team: str = "advised"
    opponents: tuple[str, ...] = Field(OPPONENTS, min_length=1)
    first_seed: int = Field(1000, ge=0)
    half_cycles: int = Field(3000, ge=10, le=100_000, description="cycles per half")

    def key(self) -> str:
        """The cache folder's name: the corpus (without ``games``) and mpades' version."""
        spec = self.model_dump(exclude={"games"}, mode="json")
        text = json.dumps({**spec, "version": mpades.__version__}, sort_keys=True)
        return f"{self.team}-{hashlib.sha256(text.encode()).hexdigest()[:12]}"

    def world(self, log_dir: str) -> dict[str, object]:
        """The world parameters of a learning game."""
        if self.half_cycles % 10:
            raise ValueError(f"half_cycles must be a multiple of 10, got {self.half_cycles}")
        return {"half_time": self.half_cycles // 10, "nr_extra_halfs": 0,
                "penalty_shoot_outs": False, "log_dir": log_dir}


def cache_root() -> Path:
    """``$MPADES_CACHE`` or ``~/.cache/mpades``."""
    return Path(os.environ.get("MPADES_CACHE") or Path.home() / ".cache" / "mpades")


def play_game(corpus: Corpus, index: int, dest: Path) -> None:
    """Play learning game ``index`` and store its .rcg at ``dest`` (atomically)."""
    from domains.soccer.cli import match_config
    from mpades.config import parse_config
    from mpades.runner import run

    with tempfile.TemporaryDirectory(dir=dest.parent, prefix=".game-") as tmp:
        opponent = corpus.opponents[index % len(corpus.opponents)]
        config = match_config(corpus.team, opponent, seed=corpus.first_seed + index,
                              world=corpus.world(tmp))
        run(parse_config(config, f"learning game {index}"), None, source="corpus")
        rcg = sorted(Path(tmp).glob("*.rcg"))
        if len(rcg) != 1:
            raise RuntimeError(f"learning game {index} wrote {len(rcg)} .rcg files")
        os.replace(rcg[0], dest)


def corpus_logs(corpus: Corpus, root: Path | None = None) -> list[str]:
    """The .rcg logs of the corpus's first ``games`` games, playing any that are missing."""
    folder = (root or cache_root()) / "soccer_corpus" / corpus.key()
    folder.mkdir(parents=True, exist_ok=True)
    paths = [folder / f"game_{i:04d}.rcg" for i in range(corpus.games)]
    # first the games no other run is playing, then wait for the rest
    for blocking in (False, True):
        for i, path in enumerate(paths):
            if path.exists():
                continue
            with open(folder / f".game_{i:04d}.lock", "w") as lock:
                try:
                    fcntl.flock(lock, fcntl.LOCK_EX | (0 if blocking else fcntl.LOCK_NB))
                except BlockingIOError:
                    continue
                if not path.exists():
                    play_game(corpus, i, path)
    return [str(p) for p in paths]

