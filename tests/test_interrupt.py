"""Interrupted runs: after SIGINT or SIGKILL at any point, a plain `snakemake <target>` completes,
leaves no partial or hidden file, and gives the files an uninterrupted run gives, byte for byte.

Real signals on a real (tiny) workflow: Snakemake runs in its own session, as from a terminal, and
the signal goes to its process group (what Ctrl-C, or `kill -9` of the group, does) or to the
Snakemake process alone. The moment is found by polling the folder (a job's log, a temporary
appearing), not by a fixed sleep, and the group is held (SIGSTOP) from that moment until the signal
is sent (interrupt), so that a loaded machine does not move the moment. The target, Fig. 2B-C, runs the FEM job fem_figure_stretching
and then the figure job, which writes a PDF, a PNG and a table.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from conftest import SNAKEFILE, run_snakemake, tiny_config
from rtgel.datasets import is_temporary
from test_caching import planned

TARGET = "results/figures/stretching.png"
FIGURE = ("results/figures/stretching.pdf", "results/figures/stretching.png", "results/figures/stretching.csv")
FEM_LOG = "results/logs/fem_figure_stretching.log"


def stretching_config() -> dict:
    """The tiny config with two drops and two speed steps in Fig. 2B-C: the FEM job takes about 2 s
    of CPU, and its dataset is there some 4 s after its log appears (measured on an idle machine)."""
    cfg = tiny_config()
    cfg["figures"]["stretching"].update(h0_over_lc=[0.75, 1.25], omega_steps_rpm=[600.0, 800.0], n_omega=5)
    cfg["plotting"]["stretching"]["shown_h0_over_lc"] = 1.25
    return cfg


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """An uninterrupted run of the target: the files every interrupted run must end up with."""
    folder = tmp_path_factory.mktemp("reference")
    run_snakemake(folder, stretching_config(), TARGET)
    return folder


def as_from_a_terminal() -> None:
    """SIGINT and SIGQUIT as a terminal's shell leaves them to a command (their default actions):
    a test run started in the background of a non-interactive shell (`cmd &`) inherits them ignored,
    and Snakemake and its jobs would then never see the SIGINT sent to them."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGQUIT, signal.SIG_DFL)


def start(folder: Path, cfg: dict) -> subprocess.Popen:
    """Snakemake on `cfg` in `folder`, in a session of its own (its jobs share its process group),
    with the signal dispositions of a command started from a terminal."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    cmd = [sys.executable, "-m", "snakemake", "-s", str(SNAKEFILE), "-d", str(folder), "--configfile", str(folder / "config.yaml"), "--cores", "2", TARGET]
    return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
                            preexec_fn=as_from_a_terminal)


def temporaries(folder: Path) -> list[Path]:
    return [p for p in (folder / "results").rglob("*") if is_temporary(p)]


def figure_being_written(folder: Path) -> bool:
    """The figure job has begun writing its files (their temporaries exist)."""
    return any(p.parent == folder / "results/figures" for p in temporaries(folder))


def wait_for(proc: subprocess.Popen, condition, timeout=120.0) -> None:
    """Poll every 5 ms until `condition()` holds; fail if Snakemake ends first."""
    deadline = time.monotonic() + timeout
    while not condition():
        assert proc.poll() is None, f"the run ended ({proc.returncode}) before the moment to interrupt it"
        assert time.monotonic() < deadline, "the moment to interrupt never came"
        time.sleep(0.005)


def interrupt(proc: subprocess.Popen, sig: int, group: bool = True) -> None:
    """Send `sig` to Snakemake's process group (or Snakemake alone) and wait until Snakemake is gone.

    The group is stopped (SIGSTOP) first and continued after `sig` is sent, so that `sig` lands at
    the moment the poll found: on a loaded machine the jobs would otherwise run on between the poll
    and the signal, and the FEM job (a few seconds) or a figure's write could finish in between."""
    os.killpg(proc.pid, signal.SIGSTOP)
    (os.killpg if group else os.kill)(proc.pid, sig)
    os.killpg(proc.pid, signal.SIGCONT)
    try:
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def kill_orphans(proc: subprocess.Popen) -> None:
    """End the jobs a killed Snakemake left running (they keep its process group)."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def results_files(folder: Path) -> dict[str, bytes]:
    """Every file under results/ but the logs, by path."""
    res = folder / "results"
    return {p.relative_to(res).as_posix(): p.read_bytes() for p in sorted(res.rglob("*")) if p.is_file() and "logs" not in p.relative_to(res).parts}


def assert_recovered(folder: Path, reference: Path) -> subprocess.CompletedProcess:
    """A plain rerun completes, leaves nothing partial or hidden, and equals the uninterrupted run."""
    started = time.monotonic()
    rerun = run_snakemake(folder, stretching_config(), TARGET)
    print(f"rerun after the interruption: {time.monotonic() - started:.1f} s")
    hidden = [p for p in (folder / "results").rglob(".*")]
    locks = list((folder / ".snakemake/locks").glob("*")) if (folder / ".snakemake/locks").is_dir() else []
    incomplete = [p for p in (folder / ".snakemake/incomplete").rglob("*") if p.is_file()] if (folder / ".snakemake/incomplete").is_dir() else []
    assert hidden == [] and locks == [] and incomplete == [], (hidden, locks, incomplete)
    got, want = results_files(folder), results_files(reference)
    assert sorted(got) == sorted(want)
    assert [name for name in want if got[name] != want[name]] == []
    return rerun


@pytest.mark.workflow
@pytest.mark.slow
def test_sigint_while_figure_is_written_case(tmp_path, reference):
    """The issue's case: SIGINT while the figure job writes left stretching.pdf without its PNG and
    CSV, and the next plain `snakemake` stopped with IncompleteFilesException. Now the three files
    appear together or not at all, and the rerun completes."""
    proc = start(tmp_path, stretching_config())
    wait_for(proc, lambda: figure_being_written(tmp_path))
    interrupt(proc, signal.SIGINT)
    present = [(tmp_path / f).exists() for f in FIGURE]
    assert all(present) or not any(present), dict(zip(FIGURE, present))
    assert temporaries(tmp_path) == []  # the job removed its own temporaries on the way out
    rerun = assert_recovered(tmp_path, reference)
    assert planned(rerun) == {"figure_stretching": 1}  # the finished FEM dataset is kept


@pytest.mark.workflow
@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_during_fem_job_case(tmp_path, reference, sig):
    """Probe: SIGINT (Ctrl-C) or SIGTERM (`kill`) during the FEM job itself (its log has appeared):
    no FEM dataset is left, and the rerun redoes the FEM."""
    proc = start(tmp_path, stretching_config())
    wait_for(proc, lambda: (tmp_path / FEM_LOG).exists())
    interrupt(proc, sig)
    assert not (tmp_path / "results/fem/figures/stretching.nc").exists()
    assert_recovered(tmp_path, reference)


@pytest.mark.workflow
@pytest.mark.slow
def test_sigkill_mid_write_case(tmp_path, reference):
    """The issue's case: SIGKILL of the run while a file is being written left its hidden `.part`
    temporary (and Snakemake's locks) behind for good. The next plain run removes both."""
    proc = start(tmp_path, stretching_config())
    wait_for(proc, lambda: bool(temporaries(tmp_path)))
    interrupt(proc, signal.SIGKILL)
    left = temporaries(tmp_path)
    assert left and list((tmp_path / ".snakemake/locks").iterdir())  # what the kill leaves
    assert_recovered(tmp_path, reference)


@pytest.mark.workflow
@pytest.mark.slow
def test_sigkill_of_snakemake_alone_case(tmp_path, reference):
    """Probe: SIGKILL of the Snakemake process alone while the FEM job runs; the job, orphaned, is
    ended too before the rerun (as a lost machine would end it)."""
    proc = start(tmp_path, stretching_config())
    wait_for(proc, lambda: (tmp_path / FEM_LOG).exists())
    interrupt(proc, signal.SIGKILL, group=False)
    kill_orphans(proc)
    assert_recovered(tmp_path, reference)


@pytest.mark.workflow
@pytest.mark.slow
def test_second_run_while_one_is_alive_case(tmp_path, reference):
    """Probe: a plain `snakemake` started while another runs in the folder must not take the live
    run's locks for a killed run's: it stops at Snakemake's lock, removing nothing, and the first
    run completes with the uninterrupted run's files.

    The first run is held (SIGSTOP to its group) while the second starts: a stopped process is
    alive and keeps its locks, and without the hold a loaded machine could finish the first run's
    FEM and figure jobs during the second's start-up, which then finds nothing to do."""
    proc = start(tmp_path, stretching_config())
    try:
        wait_for(proc, lambda: (tmp_path / FEM_LOG).exists())
        os.killpg(proc.pid, signal.SIGSTOP)
        try:
            second = run_snakemake(tmp_path, stretching_config(), TARGET, check=False)
        finally:
            os.killpg(proc.pid, signal.SIGCONT)
        assert second.returncode != 0 and "Directory cannot be locked" in second.stdout + second.stderr
        assert "left by a run that was killed" not in second.stdout + second.stderr
        assert proc.wait(timeout=300) == 0
    finally:
        kill_orphans(proc)
    assert_recovered(tmp_path, reference)


@pytest.mark.workflow
@pytest.mark.slow
def test_principle_interrupted_runs_are_followed_by_a_plain_run_that_completes(tmp_path, reference):
    """Principle: interruptions in a row, by either signal at different points (SIGKILL as the FEM
    job starts, then SIGINT as the figure is written, in the same folder), and one plain run
    after them completes with no partial or hidden file and the uninterrupted run's files."""
    proc = start(tmp_path, stretching_config())
    wait_for(proc, lambda: (tmp_path / FEM_LOG).exists())
    interrupt(proc, signal.SIGKILL)
    proc = start(tmp_path, stretching_config())
    wait_for(proc, lambda: figure_being_written(tmp_path))
    interrupt(proc, signal.SIGINT)
    assert_recovered(tmp_path, reference)
    again = run_snakemake(tmp_path, stretching_config(), "-n", TARGET)
    assert "Nothing to be done" in again.stdout + again.stderr


# ------------------------------------------------------------------ the claim on the folder (fast)

HOLD_CLAIM = """
import sys, time
from rtgel.runs import claim_workdir
claim_workdir(workdir=sys.argv[1])
print("claimed", flush=True)
time.sleep(60)
"""


def leftovers(folder: Path) -> tuple[list[Path], list[Path]]:
    """What a killed run leaves: Snakemake's locks and a temporary; and two files that are no such thing."""
    made = [folder / ".snakemake/locks/0.input.lock", folder / ".snakemake/locks/0.output.lock", folder / "results/fits/.G_x.nc.1a2b3c4d.part"]
    kept = [folder / "results/fits/G_x.nc", folder / "results/fits/.hidden-note", folder / "results/.notes.part"]
    for path in made + kept:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text("x")
    return made, kept


def test_claim_removes_a_killed_runs_locks_and_temporaries_when_alone(tmp_path):
    """With no other run alive in the folder, the locks and temporaries are a dead run's: removed;
    the results and other hidden files stay."""
    made, kept = leftovers(tmp_path)
    script = "import sys; from rtgel.runs import claim_workdir; print(*claim_workdir(workdir=sys.argv[1]))"
    proc = subprocess.run([sys.executable, "-c", script, str(tmp_path)], capture_output=True, text=True, check=True)
    assert sorted(proc.stdout.split()) == sorted(str(p.relative_to(tmp_path)) for p in made)
    assert [p.exists() for p in made + kept] == [False] * len(made) + [True] * len(kept)


def test_claim_keeps_a_live_runs_locks_and_temporaries(tmp_path):
    """A run alive in the folder (it holds its claim) keeps its locks and temporaries: a second run
    removes nothing; once the first is killed (SIGKILL: the system drops its lock), the next removes them."""
    live = subprocess.Popen([sys.executable, "-c", HOLD_CLAIM, str(tmp_path)], stdout=subprocess.PIPE, text=True)
    try:
        assert live.stdout.readline().strip() == "claimed"
        made, kept = leftovers(tmp_path)  # the live run's own locks and temporaries, and its results
        script = "import sys; from rtgel.runs import claim_workdir; print(len(claim_workdir(workdir=sys.argv[1])))"
        second = subprocess.run([sys.executable, "-c", script, str(tmp_path)], capture_output=True, text=True, check=True)
        assert second.stdout.strip() == "0" and all(p.exists() for p in made + kept)
    finally:
        live.kill()
        live.wait()
    third = subprocess.run([sys.executable, "-c", script, str(tmp_path)], capture_output=True, text=True, check=True)
    assert third.stdout.strip() == str(len(made)) and not any(p.exists() for p in made)
