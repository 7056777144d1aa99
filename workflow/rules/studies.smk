# Studies beyond Table 1 (issue 7): stability at the extremes and the
# speed/accuracy front.  Not part of `rule all`; run them by name.


rule stability:
    output:
        csv=f"{RESULTS}/stability/stability.csv",
        md=f"{RESULTS}/stability/stability.md",
        png=f"{RESULTS}/stability/stability_map.png",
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
        csv=f"{RESULTS}/front.csv",
        png=f"{RESULTS}/front.png",
    log:
        f"{LOGS}/front.log",
    benchmark:
        f"{RESULTS}/benchmarks/front.tsv"
    params:
        revolution=config["table_revolution"],
    conda:
        "../envs/sphsolver.yaml"
    shell:
        "python workflow/scripts/front.py --cases {input} --revolution {params.revolution}"
        " --out-md {output.md} --out-csv {output.csv} --out-png {output.png} > {log} 2>&1"
