rule plot_sobol:
    input:
        sobol="results/{study}/sobol.nc",
    output:
        indices=report(
            "results/{study}/figures/sobol_indices.png",
            caption="../report/sobol_indices.rst",
            category="Sensitivity",
            subcategory="{study}",
            labels={"study": "{study}", "figure": "Sobol indices"},
        ),
        convergence=report(
            "results/{study}/figures/sobol_convergence.png",
            caption="../report/sobol_convergence.rst",
            category="Sensitivity",
            subcategory="{study}",
            labels={"study": "{study}", "figure": "convergence"},
        ),
    log:
        "logs/{study}/plot_sobol.log",
    conda:
        "../envs/bdpd.yaml"
    threads: 1
    resources:
        runtime=post_runtime,
        mem_mb=post_mem_mb,
    params:
        draw="draw_sobol",
        code=DRAWING_VERSION,
        evaluations=study_evaluations,
        seed=config["seed"],
    script:
        "../scripts/plot.py"


rule plot_summary:
    input:
        summary="results/{study}/summary.nc",
    output:
        figure=report(
            "results/{study}/figures/summary.png",
            caption="../report/summary.rst",
            category="Studies",
            subcategory="{study}",
            labels={"study": "{study}", "figure": "outputs per level"},
        ),
    log:
        "logs/{study}/plot_summary.log",
    conda:
        "../envs/bdpd.yaml"
    threads: 1
    resources:
        runtime=post_runtime,
        mem_mb=post_mem_mb,
    params:
        draw="draw_summary",
        code=DRAWING_VERSION,
        evaluations=study_evaluations,
        seed=config["seed"],
    script:
        "../scripts/plot.py"


rule plot_curves:
    input:
        samples="results/{study}/samples.nc",
    output:
        figure=report(
            "results/{study}/figures/bdpd_curves.png",
            caption="../report/bdpd_curves.rst",
            category="Studies",
            subcategory="{study}",
            labels={"study": "{study}", "figure": "BDPD curves"},
        ),
    log:
        "logs/{study}/plot_curves.log",
    conda:
        "../envs/bdpd.yaml"
    threads: 1
    resources:
        runtime=post_runtime,
        mem_mb=post_mem_mb,
    params:
        draw="draw_curves",
        code=DRAWING_VERSION,
        study=study_json,
        evaluations=study_evaluations,
        seed=config["seed"],
    script:
        "../scripts/plot.py"


rule plot_scatter:
    input:
        samples="results/{study}/samples.nc",
    output:
        figure=report(
            "results/{study}/figures/scatter.png",
            caption="../report/scatter.rst",
            category="Studies",
            subcategory="{study}",
            labels={"study": "{study}", "figure": "outputs vs factors"},
        ),
    log:
        "logs/{study}/plot_scatter.log",
    conda:
        "../envs/bdpd.yaml"
    threads: 1
    resources:
        runtime=post_runtime,
        mem_mb=post_mem_mb,
    params:
        draw="draw_scatter",
        code=DRAWING_VERSION,
        study=study_json,
        evaluations=study_evaluations,
        seed=config["seed"],
    script:
        "../scripts/plot.py"


rule plot_detection:
    input:
        detection="results/{study}/detection.nc",
    output:
        roc=report(
            "results/{study}/figures/roc.png",
            caption="../report/roc.rst",
            category="Detection",
            subcategory="{study}",
            labels={"study": "{study}", "figure": "ROC"},
        ),
        pod_depth=report(
            "results/{study}/figures/pod_depth.png",
            caption="../report/pod_depth.rst",
            category="Detection",
            subcategory="{study}",
            labels={"study": "{study}", "figure": "POD vs depth"},
        ),
        pod_passes=report(
            "results/{study}/figures/pod_passes.png",
            caption="../report/pod_passes.rst",
            category="Detection",
            subcategory="{study}",
            labels={"study": "{study}", "figure": "POD vs passes"},
        ),
    log:
        "logs/{study}/plot_detection.log",
    conda:
        "../envs/bdpd.yaml"
    threads: 1
    resources:
        runtime=post_runtime,
        mem_mb=post_mem_mb,
    params:
        draw="draw_detection",
        code=DRAWING_VERSION,
        evaluations=study_evaluations,
        seed=config["seed"],
    script:
        "../scripts/plot.py"
