# Archive the run's datasets with a manifest, and compare them with a reference (rtgel.archive, rtgel.compare).
# Included last, so dataset_targets() (rules/common.smk) sees every rule of the other stages.


rule archive:
    input:
        dataset_targets(),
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
