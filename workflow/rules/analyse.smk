rule sobol:
    input:
        samples="results/{study}/samples.nc",
    output:
        sobol="results/{study}/sobol.nc",
    params:
        study=study_json,
        seed=config["seed"],
        code=CODE_VERSION,
    resources:
        runtime=post_runtime,
        mem_mb=post_mem_mb,
    threads: 1
    log:
        "logs/{study}/sobol.log",
    conda:
        "../envs/bdpd.yaml"
    script:
        "../scripts/sobol.py"


rule summary:
    input:
        samples="results/{study}/samples.nc",
    output:
        summary="results/{study}/summary.nc",
    params:
        study=study_json,
        code=CODE_VERSION,
    resources:
        runtime=post_runtime,
        mem_mb=post_mem_mb,
    threads: 1
    log:
        "logs/{study}/summary.log",
    conda:
        "../envs/bdpd.yaml"
    script:
        "../scripts/summary.py"


rule detection:
    input:
        samples="results/{study}/samples.nc",
    output:
        detection="results/{study}/detection.nc",
    params:
        study=study_json,
        seed=config["seed"],
        code=CODE_VERSION,
    resources:
        runtime=post_runtime,
        mem_mb=post_mem_mb,
    threads: 1
    log:
        "logs/{study}/detection.log",
    conda:
        "../envs/bdpd.yaml"
    script:
        "../scripts/detection.py"
