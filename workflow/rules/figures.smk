# The figures of Elhattab, Uddin & OBrien (2016), regenerated (`snakemake -j2 figures`).
# One rule per figure; each reads the samples/design of studies of the config (found
# by name, bdpd.paper_figures.FIGURES) and writes results/paper/figNN.{nc,png,svg}:
# the plotted arrays, the PNG at print resolution and an SVG. A figure whose studies
# are not in the config is left out of `figures` and `all`. Helpers: figures_common.smk.


rule paper_fig05:
    input:
        **paper_inputs("fig05"),
    output:
        **paper_outputs("fig05"),
    log:
        "logs/paper/fig05.log",
    conda:
        "../envs/bdpd.yaml"
    params:
        **paper_params("fig05"),
    script:
        "../scripts/figure.py"


rule paper_fig07:
    input:
        **paper_inputs("fig07"),
    output:
        **paper_outputs("fig07"),
    log:
        "logs/paper/fig07.log",
    conda:
        "../envs/bdpd.yaml"
    params:
        **paper_params("fig07"),
    script:
        "../scripts/figure.py"


rule paper_fig09:
    input:
        **paper_inputs("fig09"),
    output:
        **paper_outputs("fig09"),
    log:
        "logs/paper/fig09.log",
    conda:
        "../envs/bdpd.yaml"
    params:
        **paper_params("fig09"),
    script:
        "../scripts/figure.py"


rule paper_fig10:
    input:
        **paper_inputs("fig10"),
    output:
        **paper_outputs("fig10"),
    log:
        "logs/paper/fig10.log",
    conda:
        "../envs/bdpd.yaml"
    params:
        **paper_params("fig10"),
    script:
        "../scripts/figure.py"


rule paper_fig11:
    input:
        **paper_inputs("fig11"),
    output:
        **paper_outputs("fig11"),
    log:
        "logs/paper/fig11.log",
    conda:
        "../envs/bdpd.yaml"
    params:
        **paper_params("fig11"),
    script:
        "../scripts/figure.py"


rule paper_fig12:
    input:
        **paper_inputs("fig12"),
    output:
        **paper_outputs("fig12"),
    log:
        "logs/paper/fig12.log",
    conda:
        "../envs/bdpd.yaml"
    params:
        **paper_params("fig12"),
    script:
        "../scripts/figure.py"


rule paper_fig13:
    input:
        **paper_inputs("fig13"),
    output:
        **paper_outputs("fig13"),
    log:
        "logs/paper/fig13.log",
    conda:
        "../envs/bdpd.yaml"
    params:
        **paper_params("fig13"),
    script:
        "../scripts/figure.py"


rule paper_fig14:
    input:
        **paper_inputs("fig14"),
    output:
        **paper_outputs("fig14"),
    log:
        "logs/paper/fig14.log",
    conda:
        "../envs/bdpd.yaml"
    params:
        **paper_params("fig14"),
    script:
        "../scripts/figure.py"


rule paper_fig15:
    input:
        **paper_inputs("fig15"),
    output:
        **paper_outputs("fig15"),
    log:
        "logs/paper/fig15.log",
    conda:
        "../envs/bdpd.yaml"
    params:
        **paper_params("fig15"),
    script:
        "../scripts/figure.py"


rule paper_fig16:
    input:
        **paper_inputs("fig16"),
    output:
        **paper_outputs("fig16"),
    log:
        "logs/paper/fig16.log",
    conda:
        "../envs/bdpd.yaml"
    params:
        **paper_params("fig16"),
    script:
        "../scripts/figure.py"


rule paper_fig17:
    input:
        **paper_inputs("fig17"),
    output:
        **paper_outputs("fig17"),
    log:
        "logs/paper/fig17.log",
    conda:
        "../envs/bdpd.yaml"
    # the realisation builds a plate crossing per transverse position (~0.3-1 s each)
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        **paper_params("fig17"),
    script:
        "../scripts/figure.py"
