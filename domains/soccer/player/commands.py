"""One cycle's commands: at most one body command, plus neck, view, say and clang.

Skills write into a :class:`Commands`; :meth:`Commands.text` joins them into
the single message sent to the server (the server takes several commands in
one message), and :meth:`Commands.tell` tells the world model what was sent,
so it can predict the effect until the next ``see``.
"""

from __future__ import annotations

from domains.soccer.player.world import WorldModel


def _num(x: float) -> str:
    r = round(x, 2)
    return str(int(r)) if r == int(r) else f"{r:g}"


class Commands:
    """The commands of one cycle; a later body command replaces an earlier one."""

    __slots__ = ("body", "neck", "view", "say", "clang", "_turn", "_kick", "_move", "kind")

    def __init__(self) -> None:
        self.clear()

    def clear(self) -> None:
        """Start a new cycle."""
        self.body: str | None = None
        self.kind = ""  #: "dash", "turn", "kick", ... of the body command
        self.neck: str | None = None
        self.view: str | None = None
        self.say: str | None = None
        self.clang: str | None = None
        self._turn = 0.0
        self._kick: tuple[float, float] | None = None
        self._move: tuple[float, float] | None = None

    def _body(self, kind: str, text: str) -> None:
        self.body, self.kind = text, kind
        self._turn, self._kick, self._move = 0.0, None, None

    def dash(self, power: float, direction: float = 0.0) -> None:
        """``(dash POWER DIR)``; power 0..100 (backward is direction 180)."""
        if direction:
            self._body("dash", f"(dash {_num(power)} {_num(direction)})")
        else:
            self._body("dash", f"(dash {_num(power)})")

    def turn(self, moment: float) -> None:
        """``(turn MOMENT)``: the body turns by moment / (1 + inertia * speed)."""
        moment = max(-180.0, min(180.0, moment))
        self._body("turn", f"(turn {_num(moment)})")
        self._turn = moment

    def kick(self, power: float, direction: float) -> None:
        """``(kick POWER DIR)``, direction relative to the body."""
        power = max(0.0, min(100.0, power))
        self._body("kick", f"(kick {_num(power)} {_num(direction)})")
        self._kick = (power, direction)

    def tackle(self, direction: float, foul: bool = False) -> None:
        """``(tackle DIR[ on])``: push the ball toward ``direction`` (relative to the body)."""
        self._body("tackle", f"(tackle {_num(direction)}{' on' if foul else ''})")

    def catch(self, direction: float) -> None:
        """``(catch DIR)`` (goalie only), direction relative to the body."""
        self._body("catch", f"(catch {_num(direction)})")

    def move(self, x: float, y: float) -> None:
        """``(move X Y)`` in team coordinates (before kick-off, after a goal, goalie's catch)."""
        self._body("move", f"(move {_num(x)} {_num(y)})")
        self._move = (x, y)

    def turn_neck(self, moment: float) -> None:
        """``(turn_neck MOMENT)``, whole degrees so the neck stays exactly known."""
        m = int(round(moment))
        if m:
            self.neck = f"(turn_neck {m})"

    def change_view(self, width: str) -> None:
        """``(change_view narrow|normal|wide)``."""
        self.view = f"(change_view {width})"

    def say_text(self, message: str) -> None:
        """``(say "MESSAGE")`` (at most 10 characters reach the listeners)."""
        self.say = f'(say "{message}")'

    def clang_versions(self, min_ver: int, max_ver: int) -> None:
        """``(clang (ver MIN MAX))``: the CLang versions this player understands (the online
        coach's messages outside them reach it as ``(unsupported_clang)``)."""
        self.clang = f"(clang (ver {int(min_ver)} {int(max_ver)}))"

    def text(self) -> str:
        """All commands of the cycle as one message ("" if none)."""
        return "".join(c for c in (self.body, self.neck, self.view, self.say, self.clang) if c)

    def tell(self, wm: WorldModel) -> None:
        """Tell ``wm`` the body command, for its prediction until the next see."""
        wm.sent(self._turn, self._kick, self._move, self.kind == "catch")
        if self.view is not None:
            wm.view_width = self.view[13:-1]
