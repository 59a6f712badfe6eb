"""The file names of a plan's pictures, for the modules that must know them without drawing (no matplotlib)."""

from __future__ import annotations

#: The files :func:`hastar_cli.render.figures.render_folder` writes, in drawing order (stills as PNG, the default).
PICTURES = ("maneuver.gif", "map.png", "primitives.png", "path.png", "steering.png")
#: The still pictures' stems; ``--format`` picks their extension.
STILLS = ("map", "primitives", "path", "steering")
#: The stem of the trajectory picture, drawn too when the plan wrote a trajectory (a ``trajectory:`` section).
TRAJECTORY_STEM = "trajectory"
#: Formats of the stills (matplotlib writes each without extra dependencies).
STILL_FORMATS = ("png", "svg", "pdf")


def picture_names(still_format: str = "png") -> tuple[str, ...]:
    """The files :func:`hastar_cli.render.figures.render_folder` writes for ``still_format``: the GIF, then the stills."""
    return ("maneuver.gif", *(f"{stem}.{still_format}" for stem in STILLS))


#: Files of a plan folder that may be gone when it is drawn again: the pictures in every format.
REDRAWN = tuple(
    dict.fromkeys(
        [n for fmt in STILL_FORMATS for n in picture_names(fmt)] + [f"{TRAJECTORY_STEM}.{fmt}" for fmt in STILL_FORMATS]
    )
)
