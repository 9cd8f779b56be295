"""Files a package ships (layouts, studies), found by a bare name such as ``rooms9``."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True, slots=True)
class BundledFiles:
    """The files ending in ``suffix`` in ``directory``, named by their stem."""

    directory: Path
    suffix: str  # with its dot: ".txt"

    def resolve(self, spec: str | Path) -> Path:
        """The path ``spec`` stands for.

        An existing file, or anything with a suffix or a directory part, is a
        path as given; a bare name is the bundled file of that name when there
        is one.  Otherwise ``spec`` comes back unchanged, so that the error a
        reader raises names what the user typed.
        """
        path = Path(spec)
        if path.exists() or path.suffix or len(path.parts) > 1:
            return path
        bundled = self.directory / f"{path.name}{self.suffix}"
        return bundled if bundled.is_file() else path

    def names(self) -> list[str]:
        """The bundled names, sorted."""
        return sorted(p.stem for p in self.directory.glob(f"*{self.suffix}"))
