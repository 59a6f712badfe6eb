"""List the package's functions longer than a limit that do not state why (CI runs this).

    python tools/long_functions.py [--limit 80] [PATH ...]

A function may run long when splitting it would not help a reader (a compiled loop whose locals must stay
plain, a table of messages); it says so with a comment ``# long: <reason>`` in its signature or as the first
line of its body.  Exit 1 when any function is over the limit without a reason.
"""

from __future__ import annotations

import argparse
import ast
import sys
from pathlib import Path


def long_functions(path: Path, limit: int) -> list[tuple[str, int, int]]:
    text = path.read_text()
    lines = text.splitlines()
    out = []
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            first = min([node.lineno] + [d.lineno for d in node.decorator_list])
            n = (node.end_lineno or node.lineno) - first + 1
            body_start = node.body[0].lineno if node.body else node.lineno
            head = " ".join(lines[node.lineno - 1 : body_start])
            if n > limit and "# long:" not in head:
                out.append((node.name, node.lineno, n))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="*", default=["hastar_cli"])
    ap.add_argument("--limit", type=int, default=80)
    args = ap.parse_args(argv)
    bad = []
    for root in args.paths:
        for p in sorted(Path(root).rglob("*.py")) if Path(root).is_dir() else [Path(root)]:
            bad += [(p, *f) for f in long_functions(p, args.limit)]
    for p, name, line, n in bad:
        print(f"{p}:{line}: {name} is {n} lines (limit {args.limit}); split it or say why with '# long: <reason>'")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
