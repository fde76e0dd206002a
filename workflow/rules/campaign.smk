# A campaign of recorded passes (issue 13): `snakemake -j2 campaign --config
# campaign=path/to/manifest.yaml` runs `bdpd campaign` on the manifest ->
# results/campaigns/{name}/campaign.nc and its figures in the report. The manifest,
# its vehicle file and every pass file are inputs (editing any reruns the analysis;
# their SHA-256 are in campaign.nc). Helpers: campaign_common.smk.


rule campaign:
    input:
        lambda wc: f"{campaign_dir()}/campaign.nc",
        lambda wc: expand(
            "{d}/figures/{fig}.png",
            d=campaign_dir(),
            fig=["passes", "means", "bdpd", "alignment"],
        ),


rule campaign_analyse:
    input:
        unpack(campaign_inputs),
    output:
        nc="results/campaigns/{name}/campaign.nc",
    log:
        "logs/campaigns/{name}/campaign.log",
    conda:
        "../envs/bdpd.yaml"
    threads: 1
    params:
        calibrate=config["campaign_calibrate"],
        code=CODE_VERSION,
    script:
        "../scripts/campaign.py"


rule campaign_draw:
    input:
        nc="results/campaigns/{name}/campaign.nc",
    output:
        passes=report(
            "results/campaigns/{name}/figures/passes.png",
            caption="../report/campaign/passes.rst",
            category="Campaigns",
            subcategory="{name}",
            labels={"campaign": "{name}", "figure": "apparent profiles"},
        ),
        means=report(
            "results/campaigns/{name}/figures/means.png",
            caption="../report/campaign/means.rst",
            category="Campaigns",
            subcategory="{name}",
            labels={"campaign": "{name}", "figure": "mean apparent profiles"},
        ),
        bdpd=report(
            "results/campaigns/{name}/figures/bdpd.png",
            caption="../report/campaign/bdpd.rst",
            category="Campaigns",
            subcategory="{name}",
            labels={"campaign": "{name}", "figure": "BDPD"},
        ),
        alignment=report(
            "results/campaigns/{name}/figures/alignment.png",
            caption="../report/campaign/alignment.rst",
            category="Campaigns",
            subcategory="{name}",
            labels={"campaign": "{name}", "figure": "alignment"},
        ),
    log:
        "logs/campaigns/{name}/draw.log",
    conda:
        "../envs/bdpd.yaml"
    threads: 1
    params:
        code=DRAWING_VERSION,
    script:
        "../scripts/campaign_plot.py"
