"""Rule shapes: the seed-drop family (paper Eq. 5) as one dataset."""

from rtgel import pendant
from rtgel.datasets import write_dataset
from rtgel.joblog import job_log
from rtgel.pendant import family_dataset

job_log(snakemake)

cfg = snakemake.params.shapes
h0_values = list(cfg["h0_over_lc"])
limit = pendant.stability_limit(cfg["rtol"])
if cfg["include_stability_limit"]:
    h0_values.append(limit.h0)
drops = pendant.family(sorted(set(h0_values)), n_points=cfg["n_profile_points"], rtol=cfg["rtol"])
write_dataset(family_dataset(drops, limit), snakemake.output[0], rule="shapes", params=cfg)
