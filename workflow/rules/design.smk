rule design:
    output:
        design="results/{study}/design.nc",
    log:
        "logs/{study}/design.log",
    conda:
        "../envs/bdpd.yaml"
    threads: 1
    resources:
        runtime=MIN_RUNTIME,
        mem_mb=MIN_MEM_MB,
    params:
        study=study_json,
        seed=config["seed"],
        code=CODE_VERSION,
    script:
        "../scripts/design.py"
