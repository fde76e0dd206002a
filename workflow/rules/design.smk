rule design:
    output:
        design="results/{study}/design.nc",
    params:
        study=study_json,
        seed=config["seed"],
        code=CODE_VERSION,
    resources:
        runtime=MIN_RUNTIME,
        mem_mb=MIN_MEM_MB,
    threads: 1
    log:
        "logs/{study}/design.log",
    conda:
        "../envs/bdpd.yaml"
    script:
        "../scripts/design.py"
