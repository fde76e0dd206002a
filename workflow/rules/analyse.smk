rule sobol:
    input:
        samples="results/{study}/samples.nc",
    output:
        sobol="results/{study}/sobol.nc",
    log:
        "logs/{study}/sobol.log",
    conda:
        "../envs/bdpd.yaml"
    threads: 1
    resources:
        runtime=post_runtime,
        mem_mb=post_mem_mb,
    params:
        study=study_json,
        seed=config["seed"],
        code=CODE_VERSION,
    script:
        "../scripts/sobol.py"


rule summary:
    input:
        samples="results/{study}/samples.nc",
    output:
        summary="results/{study}/summary.nc",
    log:
        "logs/{study}/summary.log",
    conda:
        "../envs/bdpd.yaml"
    threads: 1
    resources:
        runtime=post_runtime,
        mem_mb=post_mem_mb,
    params:
        study=study_json,
        code=CODE_VERSION,
    script:
        "../scripts/summary.py"


rule detection:
    input:
        samples="results/{study}/samples.nc",
    output:
        detection="results/{study}/detection.nc",
    log:
        "logs/{study}/detection.log",
    conda:
        "../envs/bdpd.yaml"
    threads: 1
    resources:
        runtime=post_runtime,
        mem_mb=post_mem_mb,
    params:
        study=study_json,
        seed=config["seed"],
        code=CODE_VERSION,
    script:
        "../scripts/detection.py"
