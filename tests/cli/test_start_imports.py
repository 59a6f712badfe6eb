"""What `hastar plan --no-render` imports: start-up time is mostly imports, so the plan path leaves out what it
does not use (README "Performance").  Deterministic: a subprocess reports its sys.modules; no timing."""

import subprocess
import sys

from conftest import PAPER

from hastar_cli.native import kernels

#: Run the console script's entry point on argv, then print the modules loaded (also when it exits).
REPORT = r"""
import atexit, sys
atexit.register(lambda: print("\n".join(sorted(sys.modules)), file=sys.stderr))
sys.argv = ["hastar", *sys.argv[1:]]
from hastar_cli.cli.app import main
main()
"""


def modules_of(*argv: str) -> set[str]:
    proc = subprocess.run([sys.executable, "-c", REPORT, *argv], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    return set(proc.stderr.split())


def tops(mods: set[str], *names: str) -> list[str]:
    return sorted(m for m in mods if m.split(".")[0] in names)


def test_plan_without_pictures_imports_neither_drawing_nor_the_other_commands(tmp_path):
    mods = modules_of("plan", str(PAPER), "--no-render", "-q", "-o", str(tmp_path / "out"))
    assert (tmp_path / "out" / "path.csv").is_file()
    assert "hastar_cli.planning.planner" in mods  # it did plan
    assert tops(mods, "matplotlib", "imageio", "PIL", "rich") == []
    if kernels.VERIFY is not None:  # the compiled bounds decide every placement on this lot: shapely is not needed
        assert tops(mods, "shapely", "scipy") == []
    unused = (
        "hastar_cli.render",
        "hastar_cli.scenario.templates",
        "hastar_cli.sweep",
        "hastar_cli.trajectory",
        "hastar_cli.cli.overrides",  # no --start/--goal/--set
        "hastar_cli.cli.hints",  # the file is a scenario
    )
    for name in unused:
        assert not [m for m in mods if m == name or m.startswith(name + ".")], name


def test_the_new_command_still_finds_its_templates():
    mods = modules_of("new", "--help")
    assert "hastar_cli.scenario.templates" in mods
