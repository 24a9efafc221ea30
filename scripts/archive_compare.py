"""Rule compare_reference: this run's archive against the reference archive named in config.

Writes the report (Markdown) and table (CSV) whatever the outcome; the verdict is in the report's
header and the log. Use `python -m rtgel compare` for an exit code.
"""

from pathlib import Path

from rtgel.compare import Tolerances, compare
from rtgel.datasets import atomic_path
from rtgel.joblog import job_log

log = job_log(snakemake)

tol = Tolerances.from_config(snakemake.params.tolerances)
rows, md, table = compare(snakemake.input.archive, snakemake.input.reference, tol)
for path, text in ((snakemake.output.report, md), (snakemake.output.table, table)):
    with atomic_path(path) as tmp:
        Path(tmp).write_text(text)
bad = [r for r in rows if not r.ok]
verdict = "agree within tolerance" if not bad else f"differ: {len(bad)} of {len(rows)} rows"
log.info("%s vs %s: %s", snakemake.input.archive, snakemake.input.reference, verdict)
for r in bad:
    log.info("  %s %s: %s %s", r.dataset, r.variable, r.status, r.note)
