"""Fuzzing the CLang parser: random and mutated text, one exception type.

Each input is either random text (characters or whole CLang tokens in random
order) or a realistic message (:mod:`.samples`) mutated a few times
(characters and tokens deleted, inserted, replaced, swapped, spans cut or
doubled).  For every input the parser must either raise
:class:`~domains.soccer.clang.parser.ClangSyntaxError` (never an internal
one) or return a tree that prints to canonical text which parses back to the
same tree and prints the same again.

The test suite runs a few thousand inputs; the long run is::

    .venv/bin/python -m domains.soccer.clang.fuzz --count 100000 --seed 0
"""

from __future__ import annotations

import argparse
import random
import re
import sys
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

from domains.soccer.clang.grammar import KEYWORDS
from domains.soccer.clang.parser import ClangSyntaxError, parse
from domains.soccer.clang.printer import to_clang
from domains.soccer.clang.samples import SESSION

_CHARS = '(){}"  \t\n0123456789.+-*/<>=!_eEpdcsXYZabxyz#,;\\\r\x00é'
_KEYWORDS = sorted(KEYWORDS)
_OTHER_TOKENS = ("(", ")", "(", ")", "{", "}", '"Box"', '"a b"', "X", "r1", "0", "5", "11", "-3",
                 "1.5", ".5", "1e3", "-2.5E-1", "1e999", "9" * 12, "9" * 5000, "+", "-", "*", "/", "<", "<=", "==", "!=", ">=", ">")
_TOKEN_RE = re.compile(r'"[^"]*"|[(){}]|[^\s(){}"]+')


def random_text(rng: random.Random) -> str:
    """Random characters, or random CLang tokens joined by spaces."""
    if rng.random() < 0.3:
        return "".join(rng.choice(_CHARS) for _ in range(rng.randint(0, 60)))
    pool = _OTHER_TOKENS if rng.random() < 0.5 else _KEYWORDS
    words = [rng.choice(pool if rng.random() < 0.6 else _OTHER_TOKENS) for _ in range(rng.randint(1, 40))]
    return " ".join(words)


def mutate(rng: random.Random, text: str) -> str:
    """``text`` changed in one to four random places."""
    for _ in range(rng.choice((1, 1, 1, 2, 3, 4))):
        tokens = _TOKEN_RE.findall(text)
        kind = rng.randrange(9)
        if kind == 0 and text:  # delete a character
            i = rng.randrange(len(text))
            text = text[:i] + text[i + 1:]
        elif kind == 1:  # insert a character
            i = rng.randint(0, len(text))
            text = text[:i] + rng.choice(_CHARS) + text[i:]
        elif kind == 2 and text:  # replace a character
            i = rng.randrange(len(text))
            text = text[:i] + rng.choice(_CHARS) + text[i + 1:]
        elif kind == 3 and tokens:  # replace a token
            i = rng.randrange(len(tokens))
            tokens[i] = rng.choice(_KEYWORDS + list(_OTHER_TOKENS))
            text = " ".join(tokens)
        elif kind == 4 and len(tokens) > 1:  # swap two tokens
            i, j = rng.randrange(len(tokens)), rng.randrange(len(tokens))
            tokens[i], tokens[j] = tokens[j], tokens[i]
            text = " ".join(tokens)
        elif kind == 5 and tokens:  # delete a run of tokens
            i = rng.randrange(len(tokens))
            del tokens[i:i + rng.randint(1, 4)]
            text = " ".join(tokens)
        elif kind == 6 and text:  # double a span
            i = rng.randrange(len(text))
            j = rng.randint(i, min(len(text), i + 30))
            text = text[:j] + text[i:j] + text[j:]
        elif kind == 7 and tokens:  # another number or name, often still CLang
            i = rng.randrange(len(tokens))
            tokens[i] = rng.choice(("0", "7", "-12", "3.25", "1e2", "X", "Y1", '"Zone"'))
            text = " ".join(tokens)
        else:  # cut the text short
            text = text[: rng.randint(0, len(text))]
    return text


def inputs(count: int, seed: int = 0, corpus: Sequence[str] = SESSION) -> Iterator[str]:
    """``count`` fuzz inputs, reproducibly from ``seed``: a third random, the rest mutated."""
    rng = random.Random(seed)
    for _ in range(count):
        if rng.random() < 1 / 3:
            yield random_text(rng)
        else:
            yield mutate(rng, rng.choice(corpus))


@dataclass
class Report:
    """The outcome of a fuzz run."""

    total: int = 0
    parsed: int = 0
    rejected: int = 0
    failures: list[tuple[str, str]] = field(default_factory=list)


def check(text: str) -> tuple[bool, str | None]:
    """Parse ``text``: (whether it is CLang, what is wrong with how it was treated)."""
    try:
        tree = parse(text)
    except ClangSyntaxError as exc:
        return False, (f"internal error: {exc}" if exc.internal else None)
    except Exception as exc:  # exactly what must never happen
        return False, f"{type(exc).__name__} escaped the parser: {exc}"
    try:
        hash(tree)  # trees are hashable (rule bases key on them), however deep
        canonical = to_clang(tree)
        again = parse(canonical)
    except Exception as exc:
        return True, f"canonical text failed: {type(exc).__name__}: {exc}"
    if again != tree:
        return True, f"round trip changed the tree: {canonical}"
    if to_clang(again) != canonical:
        return True, f"printing is not idempotent: {canonical}"
    return True, None


def run(count: int, seed: int = 0) -> Report:
    """Fuzz the parser with ``count`` inputs from ``seed``."""
    report = Report()
    for text in inputs(count, seed):
        report.total += 1
        parsed, problem = check(text)
        if problem is not None:
            report.failures.append((text, problem))
        elif parsed:
            report.parsed += 1
        else:
            report.rejected += 1
    return report


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m domains.soccer.clang.fuzz``: exit code 1 if anything failed."""
    ap = argparse.ArgumentParser(prog="python -m domains.soccer.clang.fuzz", description=__doc__.split("\n")[0])
    ap.add_argument("--count", "-n", type=int, default=100_000)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    start = time.perf_counter()
    report = run(args.count, args.seed)
    seconds = time.perf_counter() - start
    print(f"{report.total} inputs in {seconds:.1f} s: {report.parsed} parsed, "
          f"{report.rejected} rejected with ClangSyntaxError, {len(report.failures)} failures")
    for text, problem in report.failures[:20]:
        print(f"FAIL {text!r}: {problem}")
    return 1 if report.failures else 0


if __name__ == "__main__":
    sys.exit(main())
