rule design:
    output:
        design="results/{study}/design.nc",
    params:
        study=study_json,
        seed=config["seed"],
        code=CODE_VERSION,
    log:
        "logs/{study}/design.log",
    conda:
        "../envs/bdpd.yaml"
    script:
        "../scripts/design.py"
