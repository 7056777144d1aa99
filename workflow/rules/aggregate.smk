# Table 1 (improvement over the circular co-rotating mixer) and the figures.


rule aggregate:
    input:
        case_files(),
    output:
        csv=f"{RESULTS}/table.csv",
        md=f"{RESULTS}/table.md",
        figures=directory(f"{RESULTS}/figures"),
    log:
        f"{LOGS}/aggregate.log",
    benchmark:
        f"{RESULTS}/benchmarks/aggregate.tsv"
    params:
        revolution=config["table_revolution"],
    conda:
        "../envs/sphsolver.yaml"
    shell:
        "python workflow/scripts/aggregate.py"
        " --cases {input}"
        " --table-csv {output.csv}"
        " --table-md {output.md}"
        " --figures {output.figures}"
        " --revolution {params.revolution}"
        " > {log} 2>&1"
