# A smoke-sized run with a deliberately failing job, for the failure test of the CI cluster
# stage (.ci/slurm_stage.sh); it needs no change to any shipped file:
#   snakemake --profile workflow/profiles/slurm all --configfile .ci/slurm_fail.yaml
# The config is valid (a depth range is not checked against 0 <= d < 1 before the run),
# but every design row with a crack depth >= 1 fails when it is evaluated: the row is
# kept as NaN with its error, and the Sobol analysis job then refuses the NaN outputs,
# names the failed samples and exits non-zero, so the run ends with "Error in rule sobol".
seed: 7
chunk_size: 8
defaults:
  bridge: {model: beam, span: 10.0, elements: 40}
  road: {class: A, approach: 20.0}
studies:
  fail_sobol:
    design: sobol
    n_base: 2                       # 2 x (1 + 2) = 6 evaluations, one evaluation job
    factors:
      damage.depth: {dist: uniform, low: 0.5, high: 1.5}
    outputs: [bdpd_peak]
    num_resamples: 10
