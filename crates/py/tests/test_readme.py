"""Every Python and shell block of README.md and crates/py/README.md, as written.

Python blocks run whole, in a fresh folder, with this interpreter. Shell blocks run line by
line, each line as written with bash, in a fresh folder whose ``dist/`` holds the wheel that
scripts/test.sh built (``target/py-wheels``), with the checkout's ``docs/img/`` folder (where
the README writes its figures) and with this interpreter's folder first on ``PATH`` (so
``pip`` and ``python`` are the test venv's).

A ``cargo run [--release] -p cli -- ARGS`` line runs ``khepera ARGS`` with the binary that
``cargo test`` built (``target/debug/khepera``, or ``$KHEPERA_BIN``): the same program, whose
results do not depend on the profile, without compiling it again in the release profile. A
line that runs until it is stopped (a server, a run at robot pace) is started, given a few
seconds, stopped with SIGINT and must exit cleanly. A line that cannot run here (a real robot
on a serial port, the test command itself, a multi-hour table) is skipped by a rule that says
why; a line no rule decides fails the test, so a new command in a README gets a decision."""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
DOCS = [ROOT / "README.md", ROOT / "crates" / "py" / "README.md"]
WHEELS = ROOT / "target" / "py-wheels"

KHEPERA = Path(os.environ.get("KHEPERA_BIN", ROOT / "target" / "debug" / "khepera"))
CARGO_RUN = r"cargo run (--release )?-p cli -- "

RUN, STOP, SKIP = "run", "stop", "skip"

# (pattern of a shell line, what to do, why), the first match deciding.
RULES: list[tuple[str, str, str]] = [
    (CARGO_RUN + r"control --robot (serial|epuck):/dev/", SKIP,
     "drives a real robot on that serial port"),
    (CARGO_RUN + r"(serve --pty|run .*--live --realtime)", STOP,
     "runs until it is stopped: a virtual robot, or a run at robot pace with a live view"),
    (CARGO_RUN, RUN, "the khepera binary cargo test built"),
    (r"bash scripts/test\.sh$", SKIP, "the test command itself, which runs this test"),
    (r"(pip install maturin && )?maturin build --release ", SKIP,
     "a release build of the extension: minutes; scripts/test.sh builds the same wheel in the "
     "dev profile, which the pip lines here install"),
    # Installs of maturin and of the wheel (with its extras): already in the test venv, so pip
    # checks them and installs nothing, after expanding the command's globs as written.
    (r"pip install ", RUN, "installs nothing new in the test venv"),
    (r"python examples/baselines_table\.py", SKIP,
     "30 seeds of every learner and three Stable-Baselines3 agents: hours"),
]


def blocks() -> list[tuple[str, str, str]]:
    """(where, language, text) of every ``sh`` and ``python`` block."""
    found = []
    for doc in DOCS:
        text = doc.read_text()
        for m in re.finditer(r"^```(sh|python)\n(.*?)^```$", text, re.S | re.M):
            line = text[: m.start()].count("\n") + 1
            found.append((f"{doc.relative_to(ROOT)}:{line}", m.group(1), m.group(2)))
    return found


def decision(line: str) -> tuple[str, str]:
    """What to do with a shell line, and why."""
    for pattern, what, why in RULES:
        if re.match(pattern, line):
            return what, why
    pytest.fail(f"no rule decides how to test this README line: {line!r}")


def as_run_here(line: str) -> str:
    """The line, with ``cargo run ... --`` as the khepera binary cargo test built."""
    if re.match(CARGO_RUN, line):
        if not KHEPERA.is_file():
            pytest.fail(f"{KHEPERA} is missing: cargo test builds it before the Python suite")
        return re.sub(CARGO_RUN, f"{KHEPERA} ", line, count=1)
    return line


def run_until_stopped(line: str, folder: Path, where: str) -> None:
    """Starts a command that runs until stopped, lets it work, and stops it with SIGINT."""
    process = subprocess.Popen(["bash", "-euo", "pipefail", "-c", f"exec {line}"], cwd=folder,
                               env=environment(), stdin=subprocess.PIPE,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        time.sleep(3)
        if process.poll() is not None:
            out, err = process.communicate()
            pytest.fail(f"{where}: {line} ended before it was stopped\n{out}\n{err}")
        process.send_signal(signal.SIGINT)
        out, err = process.communicate(timeout=30)
    finally:
        # Never left running (a live view holds its port) when the test fails.
        if process.poll() is None:
            process.kill()
            process.communicate()
    # Stopped by the signal (the default action), or by its own handler.
    assert process.returncode in (0, 130, -signal.SIGINT), f"{where}: {line}\n{out}\n{err}"
    assert out or err, f"{where}: {line} printed nothing"


@pytest.fixture()
def folder(tmp_path: Path) -> Path:
    wheels = sorted(WHEELS.glob("khepera_rl-*.whl"))
    if len(wheels) != 1:
        pytest.fail(f"expected the one wheel scripts/test.sh builds in {WHEELS}, found {wheels}")
    (tmp_path / "dist").mkdir()
    (tmp_path / "docs" / "img").mkdir(parents=True)
    shutil.copy(wheels[0], tmp_path / "dist")
    return tmp_path


def environment() -> dict[str, str]:
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env['PATH']}"
    env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"
    env["MPLBACKEND"] = "Agg"
    return env


BLOCKS = blocks()


def test_the_readmes_have_blocks() -> None:
    assert {lang for _, lang, _ in BLOCKS} == {"sh", "python"}
    assert sum(lang == "python" for _, lang, _ in BLOCKS) >= 2


@pytest.mark.parametrize(("where", "lang", "text"), BLOCKS, ids=[w for w, _, _ in BLOCKS])
def test_a_readme_block_runs_as_written(where: str, lang: str, text: str, folder: Path) -> None:
    if lang == "python":
        out = subprocess.run([sys.executable, "-c", text], cwd=folder, env=environment(),
                             capture_output=True, text=True, timeout=300)
        assert out.returncode == 0, f"{where}:\n{out.stdout}\n{out.stderr}"
        return
    ran = []
    for line in text.splitlines():
        command = line.split("  #")[0].strip()
        if not command:
            continue
        what, _ = decision(command)
        if what == SKIP:
            continue
        here = as_run_here(line)
        if what == STOP:
            run_until_stopped(here.split("  #")[0].strip(), folder, where)
        else:
            out = subprocess.run(["bash", "-euo", "pipefail", "-c", here], cwd=folder,
                                 env=environment(), capture_output=True, text=True, timeout=300)
            assert out.returncode == 0, f"{where}: {line}\n{out.stdout}\n{out.stderr}"
        ran.append(command)
    if not ran:
        pytest.skip(f"{where}: every line is skipped by a rule: "
                    + "; ".join(decision(l.split("  #")[0].strip())[1]
                                for l in text.splitlines() if l.strip()))
