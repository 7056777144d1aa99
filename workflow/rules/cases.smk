# One solver run per case: a NetCDF file with the time series and snapshots.


rule run_case:
    output:
        f"{RESULTS}/cases/{{geometry}}-{{rotation}}-re{{re}}{{variant}}.nc",
    log:
        f"{LOGS}/cases/{{geometry}}-{{rotation}}-re{{re}}{{variant}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/cases/{{geometry}}-{{rotation}}-re{{re}}{{variant}}.tsv"
    params:
        sc=config["sc"],
        particles=case_param("particles"),
        revolutions=config["revolutions"],
        scheme=case_param("scheme"),
        beta_t=case_param("beta_t"),
        shifting=case_param("shifting"),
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
        " --geometry {wildcards.geometry}"
        " --rotation {wildcards.rotation}"
        " --re {wildcards.re}"
        " --sc {params.sc}"
        " --particles {params.particles}"
        " --revolutions {params.revolutions}"
        " --scheme {params.scheme}"
        " --beta-t {params.beta_t}"
        " --shifting {params.shifting}"
        " --samples-per-revolution {params.samples}"
        " --snapshots {params.snapshots}"
        " --checkpoint-minutes {params.checkpoint_minutes}"
        " {params.resume}"
        " {params.keep_diverged}"
        " --threads {threads}"
        " --output {output}"
        " > {log} 2>&1"
