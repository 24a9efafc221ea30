"""Every job's log holds what went wrong, or what it wrote (docs/design.md#job-logs).

Before: 19 of the 34 logs of a good run were empty, and a job's traceback reached the terminal only.
The scripts run here as Snakemake's `script:` directive runs them: in a Python process of their own,
with a `snakemake` object (here a stand-in with the same attributes).
"""

import re
import subprocess
import sys
import textwrap

from conftest import ROOT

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
    missing = [n for n, (_, script) in rules.items() if "\njob_log(snakemake)\n" not in script.read_text()]
    assert missing == []
