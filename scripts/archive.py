"""Rule archive: the run's datasets, the resolved config and a manifest as one reproducible .tar.gz."""

import json
from pathlib import Path

from rtgel.archive import write_archive
from rtgel.joblog import job_log

log = job_log(snakemake)

# the rtgel checkout this script belongs to (Snakemake sets __file__ to the real script path)
repo = Path(__file__).resolve().parents[1]
manifest = write_archive(
    snakemake.output[0],
    snakemake.input,
    name=snakemake.params.name,
    config=snakemake.params.config,
    repo=repo,
)
log.info("archived %d files into %s", len(manifest["files"]), snakemake.output[0])
log.info("%s", json.dumps({"git": manifest["git"], "software": manifest["software"]}, indent=2))
