# Table 1 (improvement over the circular co-rotating mixer) and the figures.
# Outputs flagged report() go into `snakemake --report`, with the captions in
# workflow/report/ (paths relative to this file).


rule table:
    input:
        case_files(),
    output:
        csv=report(
            f"{RESULTS}/table.csv",
            caption="../report/table.rst",
            category="Table 1",
            labels={"table": "Table 1, full precision (CSV, download)"},
        ),
        md=f"{RESULTS}/table.md",
        # the report shows HTML inline, CSV only as a download
        html=report(
            f"{RESULTS}/table.html",
            caption="../report/table.rst",
            category="Table 1",
            labels={"table": "Table 1"},
        ),
    log:
        f"{LOGS}/table.log",
    benchmark:
        f"{RESULTS}/benchmarks/table.tsv"
    params:
        revolution=config["table_revolution"],
        paired=PAIRED,
        common=table_common_args(),
    conda:
        "../envs/sphsolver.yaml"
    shell:
        "python workflow/scripts/table.py"
        " --cases {input}"
        " --table-csv {output.csv}"
        " --table-md {output.md}"
        " --revolution {params.revolution}"
        " --table-html {output.html}"
        " --paired-axes {params.paired}"
        " {params.common}"
        " > {log} 2>&1"


rule figures:
    input:
        case_files(),
    output:
        report(
            directory(f"{RESULTS}/figures"),
            patterns=["{name}.png"],
            caption="../report/figures.rst",
            category="Figures",
            subcategory=lambda w: (
                "Snapshots (Figs. 5, 8, 11)" if w.name.startswith("snapshots_")
                else "Contours and streamlines (Figs. 6, 9, 12)" if w.name.startswith("contours_")
                else "Mixing index (Fig. 10)"
            ),
            labels=lambda w: (
                {"case": w.name.split("_", 1)[1]}
                if w.name.startswith(("snapshots_", "contours_"))
                else {"figure": w.name}
            ),
        ),
    log:
        f"{LOGS}/figures.log",
    benchmark:
        f"{RESULTS}/benchmarks/figures.tsv"
    params:
        paired=PAIRED,
    conda:
        "../envs/sphsolver.yaml"
    shell:
        "python workflow/scripts/figures.py"
        " --cases {input}"
        " --figures {output}"
        " --paired-axes {params.paired}"
        " > {log} 2>&1"


rule findings:
    input:
        case_files(),
    output:
        f"{RESULTS}/findings.md",
    log:
        f"{LOGS}/findings.log",
    params:
        revolution=config["table_revolution"],
    conda:
        "../envs/sphsolver.yaml"
    shell:
        "python workflow/scripts/findings.py --cases {input} --revolution {params.revolution}"
        " --out-md {output} > {log} 2>&1"
