"""Every job's log holds what went wrong, or what it wrote (docs/design.md#job-logs).

Before: 19 of the 34 logs of a good run were empty, and a job's traceback reached the terminal only;
a run stopped by SIGTERM said a job had not completed when every job had.
The scripts run here as Snakemake's `script:` directive runs them: in a Python process of their own,
with a `snakemake` object (here a stand-in with the same attributes).
"""

import re
import signal
import subprocess
import sys
import textwrap
import time

import pytest
import yaml

from conftest import ROOT, run_snakemake

RUN_SCRIPT = textwrap.dedent("""\
    import runpy, sys, types

    class Named(list):
        def __init__(self, items=(), **named):
            super().__init__(items or named.values())
            self.__dict__.update(named)
        def items(self):
            return self.__dict__.items()

    log, script, output, *inputs = sys.argv[1:]
    snakemake = types.SimpleNamespace(
        rule="fit_summary", log=[log], input=Named(initial=inputs, beta=inputs[0], hairs=[], drops=[]),
        output=Named([output]), params=Named(), wildcards=Named(), threads=1)
    runpy.run_path(script, init_globals={"snakemake": snakemake}, run_name="__main__")
    """)


def _run(tmp_path, *inputs):
    log, output = tmp_path / "job.log", tmp_path / "summary.csv"
    cmd = [sys.executable, "-c", RUN_SCRIPT, str(log), str(ROOT / "scripts/fit_summary.py"), str(output), *map(str, inputs)]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp_path)
    return proc, log.read_text(), output


def test_a_failing_jobs_traceback_reaches_its_log(tmp_path):
    """The exception that ends a job is in its log, with its traceback; the terminal still shows it."""
    proc, log, output = _run(tmp_path, tmp_path / "missing.csv")
    assert proc.returncode != 0 and not output.exists()
    assert log.startswith("rule fit_summary\n") and "failed:\nTraceback (most recent call last):" in log
    assert "FileNotFoundError" in log and "missing.csv" in log and "done:" not in log
    assert "FileNotFoundError" in proc.stderr


def test_a_good_jobs_log_says_what_it_wrote(tmp_path):
    beta = tmp_path / "beta.csv"
    beta.write_text("name,value\nbeta,0.29\n")
    proc, log, output = _run(tmp_path, beta)
    assert proc.returncode == 0 and output.exists(), proc.stderr
    assert re.search(rf"done: {re.escape(str(output))}; [0-9.]+ s CPU, peak memory \d+ MB", log), log


SLOW_JOB = textwrap.dedent("""\
    import sys, time, types
    from rtgel.datasets import atomic_path
    from rtgel.joblog import job_log

    log, output = sys.argv[1:]
    snakemake = types.SimpleNamespace(rule="slow", log=[log], output=[output], params=None,
                                      wildcards=types.SimpleNamespace(items=lambda: {}.items()))
    job_log(snakemake)
    with atomic_path(output) as tmp:
        open(tmp, "w").write("half")
        print("writing", flush=True)
        time.sleep(60)
    """)


def test_a_job_stopped_by_sigterm_says_so_in_its_log(tmp_path):
    """Checked against the process and the folder, not the log alone: the job exits with the
    conventional 128 + 15, its log says it was stopped and where (no "done:"), and its unfinished
    write leaves neither output nor temporary. (SIGKILL cannot be caught: docs/design.md#job-logs.)"""
    log, output, script = tmp_path / "slow.log", tmp_path / "out.txt", tmp_path / "slow.py"
    script.write_text(SLOW_JOB)
    proc = subprocess.Popen([sys.executable, str(script), str(log), str(output)], cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert proc.stdout.readline() == "writing\n", proc.stderr.read()
    proc.send_signal(signal.SIGTERM)
    proc.communicate(timeout=30)
    text = log.read_text()
    assert proc.returncode == 128 + signal.SIGTERM, text
    assert text.startswith("rule slow\n") and "stopped by SIGTERM (signal 15): the job did not finish" in text
    assert f'File "{script}", line' in text and "done:" not in text  # where it was
    assert sorted(p.name for p in tmp_path.iterdir()) == ["slow.log", "slow.py"]


def test_every_rule_with_a_script_has_a_log_and_its_script_sets_it_up():
    """The class, not the sample: every `script:` rule of the workflow declares a log, and its script
    calls job_log(snakemake) before its work."""
    rules = {}
    for smk in sorted((ROOT / "workflow/rules").glob("*.smk")):
        for block in re.split(r"\n(?=rule \w+:)", smk.read_text())[1:]:
            name = re.match(r"rule (\w+):", block).group(1)
            script = re.search(r'script:\s*\n\s*"([^"]+)"', block)
            if script:
                rules[name] = ("log:" in block, (smk.parent / script.group(1)).resolve())
    assert len(rules) >= 25
    assert [n for n, (has_log, _) in rules.items() if not has_log] == []
    missing = [n for n, (_, script) in rules.items() if not re.search(r"\n(log = )?job_log\(snakemake\)\n", script.read_text())]
    assert missing == []


def test_no_script_writes_its_log_but_through_job_log():
    """The class: a script that opened snakemake.log[0] itself after job_log wrote over the job's lines
    (before: archive.log began 'archived 34 fdone: …', compare_reference.log 'results/archive/rtgel-rdone: …',
    a failing fit_G_drops log with 133 NUL bytes, its rule and data-file lines lost). Only job_log opens it."""
    writers = [p.name for p in sorted((ROOT / "scripts").glob("*.py"))
               if re.search(r"snakemake\.log\b(?!\)\n)", p.read_text().replace("job_log(snakemake)", ""))]
    assert writers == []


# ------------------------------------------------------------------ a run stopped by a signal

STOPPED = """Will exit after finishing currently running jobs (scheduler).
Finished jobid: 0 (Rule: instability)
1 of 2 steps (50%) done
Will exit after finishing currently running jobs (scheduler).
Finished jobid: 1 (Rule: shapes)
{done} of 2 steps ({pct}%) done
Will exit after finishing currently running jobs (scheduler).
Shutting down, this might take some time.
"""


def test_the_stop_note_tells_a_stopped_run_from_a_failed_one():
    """Snakemake's own log decides: a graceful stop without any "Error in rule" is no failure."""
    from rtgel.runs import stop_note

    assert "every planned job finished (2 of 2 steps)" in stop_note(STOPPED.format(done=2, pct=100))
    assert "1 of 2 steps were done" in stop_note(STOPPED.replace("{done} of 2 steps ({pct}%) done\n", ""))
    assert stop_note(STOPPED.format(done=2, pct=100) + "Error in rule shapes:\n") is None
    assert stop_note("Finished jobid: 0 (Rule: shapes)\n1 of 1 steps (100%) done\n") is None


@pytest.mark.slow
def test_sigterm_after_every_job_finished_says_no_job_failed(tmp_path, tiny):
    """Before: Snakemake answered SIGTERM with "At least one job did not complete successfully" although
    every job it had started finished and wrote its outputs. That message stays (it is Snakemake's); the
    Snakefile's onerror adds that no job failed, and the outputs are whole: the next dry run has nothing to do."""
    targets = ["results/shapes/shapes.nc", "results/shapes/instability.nc"]
    cfg_path = tmp_path / "config.yaml"
    cfg_path.write_text(yaml.safe_dump(tiny, sort_keys=False))
    cmd = [sys.executable, "-m", "snakemake", *targets, "-s", str(ROOT / "Snakefile"), "-d", str(tmp_path),
           "--configfile", str(cfg_path), "--cores", "2"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    deadline = time.time() + 300
    while not (tmp_path / "results/logs/instability.log").exists() and time.time() < deadline:
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    out, _ = proc.communicate(timeout=300)
    assert proc.returncode != 0 and "rtgel: no job failed" in out, out[-3000:]
    assert all((tmp_path / t).exists() for t in targets)
    again = run_snakemake(tmp_path, tiny, *targets, "-n")
    assert "Nothing to be done" in again.stdout + again.stderr
