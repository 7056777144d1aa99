# Studies beyond Table 1 (issue 7): stability at the extremes and the
# speed/accuracy front.  Not part of `rule all`; run them by name.  Their
# report() outputs enter `snakemake --report` when the target is named, e.g.
# `snakemake --report report.zip all stability` (captions: workflow/report/).


rule stability:
    output:
        csv=report(
            f"{RESULTS}/stability/stability.csv",
            caption="../report/stability.rst",
            category="Stability",
            labels={"result": "every run (CSV, download)"},
        ),
        md=f"{RESULTS}/stability/stability.md",
        png=report(
            f"{RESULTS}/stability/stability_map.png",
            caption="../report/stability.rst",
            category="Stability",
            labels={"result": "stability map, Re x beta_t"},
        ),
    log:
        f"{LOGS}/stability.log",
    benchmark:
        f"{RESULTS}/benchmarks/stability.tsv"
    params:
        steps=config["stability_steps"],
    conda:
        "../envs/sphsolver.yaml"
    shell:
        "python workflow/scripts/stability.py --steps {params.steps} --out $(dirname {output.csv})"
        " > {log} 2>&1"


rule front:
    input:
        case_files(),
    output:
        md=f"{RESULTS}/front.md",
        csv=report(
            f"{RESULTS}/front.csv",
            caption="../report/front.rst",
            category="Speed vs accuracy",
            subcategory="Mixer",
            labels={"result": "every run (CSV, download)"},
        ),
        png=report(
            f"{RESULTS}/front.png",
            caption="../report/front.rst",
            category="Speed vs accuracy",
            subcategory="Mixer",
            labels={"result": "error vs wall time"},
        ),
    log:
        f"{LOGS}/front.log",
    params:
        revolution=config["table_revolution"],
    conda:
        "../envs/sphsolver.yaml"
    shell:
        "python workflow/scripts/front.py mixer --cases {input} --revolution {params.revolution}"
        " --out-md {output.md} --out-csv {output.csv} --out-png {output.png} > {log} 2>&1"


# Resolution error bars of Table 1: the same sweep at error_bar_particles.


rule errorbars:
    input:
        fine=case_files(),
        coarse=error_bar_files(),
    output:
        md=f"{RESULTS}/table_errorbars.md",
        csv=report(
            f"{RESULTS}/table_errorbars.csv",
            caption="../report/errorbars.rst",
            category="Error bars",
            labels={"result": "Table 1 with error bars (CSV, download)"},
        ),
    log:
        f"{LOGS}/errorbars.log",
    params:
        revolution=config["table_revolution"],
    conda:
        "../envs/sphsolver.yaml"
    shell:
        "python workflow/scripts/errorbars.py --fine {input.fine} --coarse {input.coarse}"
        " --revolution {params.revolution} --out-md {output.md} --out-csv {output.csv}"
        " > {log} 2>&1"


# Speed/accuracy front of SPHERIC test 6: resolution x scheme x beta_t x c0 x
# shifting form at one Re, with the validation set's physics options (or the
# front's own `physics`, in the config).


rule spheric6_front_case:
    output:
        f"{RESULTS}/spheric6_front/spheric6_Re{{sre}}_{{scheme}}_n{{n}}_bt{{bt}}_c{{c0}}_{{form}}.nc",
    log:
        f"{LOGS}/spheric6_front/spheric6_Re{{sre}}_{{scheme}}_n{{n}}_bt{{bt}}_c{{c0}}_{{form}}.log",
    wildcard_constraints:
        sre=r"\d+",
        scheme="|".join(SCHEMES),
        n=r"\d+",
        bt=r"[0-9.]+",
        c0=r"[0-9.]+",
        form="|".join(SHIFTING_FORMS),
    params:
        t_end=config["spheric6_front"]["t_end"],
        physics=spheric6_physics_flags(config["spheric6_front"].get(
            "physics", config["spheric6_validation"])),
        checkpoint_minutes=config["checkpoint_minutes"],
        resume=resume_flag,
    conda:
        "../envs/sphsolver.yaml"
    threads: 1
    shell:
        "python workflow/scripts/spheric6.py --re {wildcards.sre} --scheme {wildcards.scheme}"
        " --particles {wildcards.n} --beta-t {wildcards.bt} --c0 {wildcards.c0}"
        " --shifting-form {wildcards.form} {params.physics} --t-end {params.t_end}"
        " --checkpoint-minutes {params.checkpoint_minutes} {params.resume}"
        " --threads {threads} --output {output} > {log} 2>&1"
        # a run the watchdog stops is a point of the front (status attribute)
        " || grep -q 'status diverged' {log}"


rule spheric6_front:
    input:
        spheric6_front_files(),
    output:
        md=f"{RESULTS}/spheric6_front/front.md",
        csv=report(
            f"{RESULTS}/spheric6_front/front.csv",
            caption="../report/spheric6_front.rst",
            category="Speed vs accuracy",
            subcategory="SPHERIC test 6",
            labels={"result": "every run (CSV, download)"},
        ),
        png=report(
            f"{RESULTS}/spheric6_front/front.png",
            caption="../report/spheric6_front.rst",
            category="Speed vs accuracy",
            subcategory="SPHERIC test 6",
            labels={"result": "error vs wall time"},
        ),
    log:
        f"{LOGS}/spheric6_front/front.log",
    params:
        second=spheric6_front_second_solution(),
    conda:
        "../envs/sphsolver.yaml"
    shell:
        "python workflow/scripts/front.py spheric6 --cases {input} {params.second}"
        " --out-md {output.md} --out-csv {output.csv} --out-png {output.png} > {log} 2>&1"


# SPHERIC benchmark test 6 (moving square), paper section 6: both schemes at the
# benchmark's three Reynolds numbers, with the settings of config key
# spheric6_validation (the study's defaults, sphsolver.studies.spheric6.SOLVER:
# 40,000 particles, c0 = 20, the wall clearance of 0.25 dx, the bulk viscosity
# zeta / rho0 = 3 and the acoustic damper of the box's longest waves; README
# "SPHERIC test 6").  The folder's earlier sets keep their suffixes (_c40: c0 =
# 40; _xi0: no acoustic damper; _zeta0: neither damper; _n20000: the paper's
# 20,000 particles).  About 8-16 min per run on one core, by host; the runs
# checkpoint and resume.


rule spheric6_case:
    output:
        f"{RESULTS}/validation/spheric6_Re{{sre}}_{{scheme}}.nc",
    log:
        f"{LOGS}/validation/spheric6_Re{{sre}}_{{scheme}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/validation/spheric6_Re{{sre}}_{{scheme}}.tsv"
    wildcard_constraints:
        sre=r"\d+",
        scheme="|".join(SCHEMES),
    conda:
        "../envs/sphsolver.yaml"
    params:
        v=config["spheric6_validation"],
        physics=spheric6_physics_flags(config["spheric6_validation"]),
        checkpoint_minutes=config["checkpoint_minutes"],
        resume=resume_flag,
    threads: 1
    shell:
        "python workflow/scripts/spheric6.py --re {wildcards.sre} --scheme {wildcards.scheme}"
        " --particles {params.v[particles]} --c0 {params.v[c0]} {params.physics}"
        " --t-end {params.v[t_end]}"
        " --checkpoint-minutes {params.checkpoint_minutes} {params.resume}"
        " --threads {threads} --output {output} > {log} 2>&1"
        # a run the watchdog stops (the standard scheme at Re 100 and 150) is a
        # result: its file records the diagnosis in the 'status' attribute
        " || grep -q 'status diverged' {log}"


rule validation:
    input:
        spheric6_files(),
    output:
        table=report(
            f"{RESULTS}/validation/spheric6_table.md",
            caption="../report/spheric6.rst",
            category="Validation",
            subcategory="SPHERIC test 6",
            labels={"result": "every run (Markdown, download)"},
        ),
        figure=report(
            f"{RESULTS}/validation/spheric6_cd.png",
            caption="../report/spheric6.rst",
            category="Validation",
            subcategory="SPHERIC test 6",
            labels={"result": "C_D vs time"},
        ),
    log:
        f"{LOGS}/validation/report.log",
    conda:
        "../envs/sphsolver.yaml"
    shell:
        # every run in the folder, not only the six: the table and the resolution
        # figure also show the earlier sets (*_n20000, *_zeta0, ...)
        "python workflow/scripts/spheric6_report.py"
        " --output-dir $(dirname {output.table}) > {log} 2>&1"


# The micromixer regime (issue 16): cost and D(revolution) against Re, with
# config/low_re.yaml (`snakemake --cores 2 low_re --configfile config/low_re.yaml`).


rule low_re:
    input:
        case_files(),
    output:
        csv=report(
            f"{RESULTS}/low_re.csv",
            caption="../report/low_re.rst",
            category="Micromixer regime",
            labels={"result": "every run (CSV, download)"},
        ),
        md=f"{RESULTS}/low_re.md",
        png=report(
            f"{RESULTS}/low_re.png",
            caption="../report/low_re.rst",
            category="Micromixer regime",
            labels={"result": "D against revolutions across Re"},
        ),
    log:
        f"{LOGS}/low_re.log",
    conda:
        "../envs/sphsolver.yaml"
    shell:
        "python workflow/scripts/low_re.py --cases {input}"
        " --out-csv {output.csv} --out-md {output.md} --out-png {output.png} > {log} 2>&1"
