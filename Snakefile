# bdpd: Monte Carlo and Sobol uncertainty studies of drive-by bridge monitoring.
# Run: snakemake -j2 all   (config/config.yaml; see config/README.md)
from snakemake.utils import min_version

min_version("9.2")  # 9.0.0 and 9.1.0 (tested): a changed param reruns nothing


# The default config file, config/config.yaml, comes from the default profile
# (profiles/default -> workflow/profiles/default); --configfile replaces it.


include: "workflow/rules/common.smk"
include: "workflow/rules/design.smk"
include: "workflow/rules/evaluate.smk"
include: "workflow/rules/analyse.smk"
include: "workflow/rules/plots.smk"
include: "workflow/rules/figures_common.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/campaign_common.smk"
include: "workflow/rules/campaign.smk"


report: "workflow/report/workflow.rst"


rule all:
    default_target: True
    input:
        all_targets(),  # every study's outputs and the paper figures (figures.smk)


# The figures of the paper, regenerated: results/paper/figNN.{png,svg,nc}
# (docs/reproduction.md).
rule figures:
    input:
        paper_figure_targets(),
