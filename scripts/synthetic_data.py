"""Rule synthetic_data: the synthetic drop set and hair patterns (labelled synthetic) from the paper's parameters."""

import xarray as xr

from rtgel.datasets import read_dataset, write_dataset
from rtgel.fits import SYNTHETIC_NOTE, heights_dataset, synthetic_sets
from rtgel.joblog import job_log
from rtgel.measurements import write_heights

job_log(snakemake)

cfg = snakemake.params.synthetic
cut = float(read_dataset(snakemake.input.shapes).attrs["stability_limit_h0_over_lc"])
sets = synthetic_sets(cfg, cut, read_dataset(snakemake.input.fem[0]) if snakemake.input.fem else None)
groups = {}
for path in snakemake.output.csv:
    name = path.rsplit("/", 1)[-1][: -len(".csv")]
    h, meta = sets[name]
    column = "h0_over_lc" if meta["kind"] == "drops" else "h_over_lc"
    write_heights(path, h, [SYNTHETIC_NOTE, f"dataset: {name}"] + [f"{k}: {v}" for k, v in meta.items()], column=column)
    groups[name] = heights_dataset(h, meta, name)
ds = xr.Dataset(attrs={"title": "Synthetic drop and hair height sets drawn with the paper's parameters", "source": "random draws from the model distributions (rtgel.stats)", "synthetic": "true", "note": SYNTHETIC_NOTE, "datasets": ", ".join(groups)})
for name, g in groups.items():
    ds[f"{name}"] = g["h_over_lc"].rename(sample=f"sample_{name}")
    ds[f"{name}"].attrs.update({k: v for k, v in g.attrs.items() if k != "dataset"})
    ds = ds.assign_coords({f"sample_{name}": (f"sample_{name}", g["sample"].values, {"units": "1", "long_name": f"sample index of {name}"})})
write_dataset(ds, snakemake.output.nc, rule="synthetic_data", params=cfg)
