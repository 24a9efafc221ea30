# Archive the run's datasets with a manifest, and compare them with a reference (rtgel.archive, rtgel.compare).


rule archive:
    input:
        # an input function: collected from every rule when the archive is wanted (`snakemake all`),
        # not at every start-up (docs/design.md#start-up)
        lambda wildcards: dataset_targets(),
    output:
        archive_path(),
    log:
        f"{LOGS}/archive.log",
    params:
        name=config["archive"]["name"],
        config=archived_config(),
    script:
        "../../scripts/archive.py"


rule compare_reference:
    input:
        archive=archive_path(),
        reference=reference_archive,
    output:
        report=f"{COMPARE}/{config['archive']['name']}_vs_reference.md",
        table=f"{COMPARE}/{config['archive']['name']}_vs_reference.csv",
    log:
        f"{LOGS}/compare_reference.log",
    params:
        tolerances=config["archive"]["compare"],
    script:
        "../../scripts/archive_compare.py"
