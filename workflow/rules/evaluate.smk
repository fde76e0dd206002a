rule evaluate:
    input:
        design="results/{study}/design.nc",
        vehicles=vehicle_files,
    output:
        chunk="results/{study}/chunks/{chunk}.nc",
    log:
        "logs/{study}/evaluate_{chunk}.log",
    benchmark:
        "logs/{study}/evaluate_{chunk}.benchmark.tsv"
    conda:
        "../envs/bdpd.yaml"
    threads: 1
    resources:
        runtime=evaluate_runtime,
        mem_mb=evaluate_mem_mb,
    params:
        study=study_json,
        rows=chunk_rows,
        seed=config["seed"],
        code=CODE_VERSION,
    script:
        "../scripts/evaluate.py"


rule gather:
    input:
        design="results/{study}/design.nc",
        chunks=chunk_files,
    output:
        samples="results/{study}/samples.nc",
    log:
        "logs/{study}/gather.log",
    conda:
        "../envs/bdpd.yaml"
    threads: 1
    resources:
        runtime=post_runtime,
        mem_mb=post_mem_mb,
    params:
        code=CODE_VERSION,
    script:
        "../scripts/gather.py"
