# One solver run per case: a NetCDF file with the time series and snapshots.
# The case's sweep-axis options come from sphsolver.studies.sweep (common.smk).


rule run_case:
    output:
        f"{RESULTS}/cases/{{case}}.nc",
    log:
        f"{LOGS}/cases/{{case}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/cases/{{case}}.tsv"
    params:
        axes=case_args,
        revolutions=config["revolutions"],
        samples=config["samples_per_revolution"],
        snapshots=snapshot_revolutions(),
        checkpoint_minutes=config["checkpoint_minutes"],
        resume=resume_flag,
        keep_diverged=keep_diverged_flag,
    conda:
        "../envs/sphsolver.yaml"
    threads: 1
    shell:
        "python workflow/scripts/run_case.py"
        " {params.axes}"
        " --revolutions {params.revolutions}"
        " --samples-per-revolution {params.samples}"
        " --snapshots {params.snapshots}"
        " --checkpoint-minutes {params.checkpoint_minutes}"
        " {params.resume}"
        " {params.keep_diverged}"
        " --threads {threads}"
        " --output {output}"
        " > {log} 2>&1"
