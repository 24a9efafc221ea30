"""A job's log file holds what the job did and what went wrong (results/logs/<rule>.log).

Snakemake's `script:` directive runs each rule's script in its own Python process and leaves the
log file to it: a script that only logs on success leaves an empty log, and a traceback goes to the
terminal alone. ``job_log(snakemake)``, the first call of every script in scripts/, sends the job's
logging and warnings to its log, writes there the data files the job read with their checksums
(its params entry ``data``, rtgel.runs.file_checksums) and, when the process ends, either the
traceback of the exception that ended it or a closing line with the outputs and the CPU time.

A job stopped by SIGTERM (sent to the run's whole process group: `kill -- -PGID`, `timeout`, a
cluster's scheduler at a time limit) writes so in its log, with where it was, and exits with the
conventional code 128 + 15 = 143 through SystemExit, so that its unfinished writes remove their
temporaries (rtgel.datasets.atomic_path). Python runs the handler between bytecodes: a job inside a
long call of compiled code (an NGSolve solve) stops when that call returns. SIGKILL cannot be
caught: a job killed so leaves its log as it was (docs/design.md#job-logs).
"""

from __future__ import annotations

import atexit
import logging
import resource
import signal
import sys
import time
import traceback

#: The logger of the job's own lines (the rest of rtgel logs under its module names).
LOGGER = "rtgel.job"


def job_log(snakemake) -> logging.Logger:
    """Set up the log of the Snakemake job `snakemake` (the object a rule's script is given) and
    return its logger. Call once, at the start of the script."""
    logging.basicConfig(filename=snakemake.log[0], filemode="w", level=logging.INFO, format="%(message)s", force=True)
    logging.captureWarnings(True)
    log = logging.getLogger(LOGGER)
    wildcards = ", ".join(f"{k}={v}" for k, v in dict(snakemake.wildcards.items()).items())
    log.info("rule %s%s", snakemake.rule, f" ({wildcards})" if wildcards else "")
    for path, digest in (getattr(snakemake.params, "data", None) or {}).items():
        log.info("data file %s, sha256 %s", path, digest)
    state = {"failed": False, "cpu": time.process_time()}
    previous = sys.excepthook

    def log_failure(kind, value, tb):
        state["failed"] = True
        log.error("failed:\n%s", "".join(traceback.format_exception(kind, value, tb)).rstrip())
        logging.shutdown()
        previous(kind, value, tb)

    def log_end():
        if not state["failed"]:
            from .runs import record_sizes  # the sizes the start-up's damage check compares (rtgel.runs)

            record_sizes(snakemake.output)
            peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
            log.info("done: %s; %.2f s CPU, peak memory %.0f MB", ", ".join(map(str, snakemake.output)),
                     time.process_time() - state["cpu"], peak_mb)

    def log_stop(signum, frame):
        state["failed"] = True
        where = "".join(traceback.format_stack(frame)).rstrip() if frame is not None else "(no Python frame)"
        log.error("stopped by SIGTERM (signal %d): the job did not finish; its outputs are not written. It was at:\n%s",
                  signum, where)
        for handler in logging.getLogger().handlers:
            handler.flush()
        raise SystemExit(128 + signum)  # unwinds the writes in progress (their temporaries go)

    sys.excepthook = log_failure
    atexit.register(log_end)
    signal.signal(signal.SIGTERM, log_stop)
    return log
