"""Run the README's quick start against an installed mazeplan, from a temporary folder.

Usage (CI): VENV/bin/python .ci/installed.py README.md tests/data/ros, with VENV a fresh virtual
environment holding only the built wheel and its dependencies, and the current folder outside the
checkout. Runs the quick start's commands (``.venv/bin/`` replaced by the venv's), its Python
example as a doctest, ``mazeplan paper --quick`` (what ``make demo`` runs) and a ROS map planned
end to end. Exits non-zero at the first failure.
"""

from __future__ import annotations

import doctest
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path


def quick_start(readme: str) -> str:
    """The README's quick start section."""
    start = readme.index("## Quick start")
    return readme[start:readme.index("\n## ", start + 1)]


def run(argv: list[str]) -> None:
    print("$", shlex.join(argv), flush=True)
    subprocess.run(argv, check=True)


def main(readme_path: str, ros_data: str) -> int:
    import mazeplan

    here = Path.cwd().resolve()
    bin_dir = Path(sys.executable).parent
    installed = Path(mazeplan.__file__).resolve()
    checkout = Path(readme_path).resolve().parent
    if checkout in installed.parents or checkout in here.parents or here == checkout:
        print(f"mazeplan comes from {installed}, run in {here}: not an installed copy outside {checkout}")
        return 1
    print(f"mazeplan {mazeplan.__version__} from {installed}")
    section = quick_start(Path(readme_path).read_text())
    commands = [line for block in re.findall(r"```sh\n(.*?)```", section, re.S) for line in block.splitlines()
                if line.startswith(".venv/bin/mazeplan ")]
    if not commands:
        print("no quick start commands found in the README")
        return 1
    for line in commands:
        argv = shlex.split(line.split("#")[0])
        run([str(bin_dir / "mazeplan"), *argv[1:]])
    run([str(bin_dir / "mazeplan"), "paper", "--quick", "--out", "out/paper"])
    if not (here / "out" / "paper" / "report.html").is_file():
        print("mazeplan paper --quick wrote no report")
        return 1
    for python in re.findall(r"```python\n(.*?)```", section, re.S):
        test = doctest.DocTestParser().get_doctest(python, {}, "README quick start", readme_path, 0)
        runner = doctest.DocTestRunner()
        runner.run(test)
        if runner.failures or not runner.tries:
            return 1
        print(f"README quick start: {runner.tries} Python examples passed")
    for name in ("lab.yaml", "lab.pgm", "lab.terrain.png"):
        shutil.copy(Path(ros_data) / name, here / name)
    run([str(bin_dir / "mazeplan"), "solve", "lab.yaml", "--start-xy=-1.57,-0.52", "--goal-xy=1.52,0.97",
         "--terrain-layer", "lab.terrain.png", "--path-out", "path.csv"])
    rows = (here / "path.csv").read_text().splitlines()
    print(f"path.csv: {len(rows) - 1} poses, first {rows[1]}")
    print("the quick start runs from an installed wheel")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
