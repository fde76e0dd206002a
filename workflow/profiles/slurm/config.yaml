# SLURM profile for snakemake-executor-plugin-slurm (pip install -e '.[slurm]').
# From the repository root on a login node of the cluster:
#
#   snakemake --profile workflow/profiles/slurm all [--configfile config/smoke.yaml]
#
# Every job becomes one SLURM job (sbatch, then srun inside it) running the same
# Python environment, so the repository and the venv must be on a file system that
# the compute nodes share. The workflow's default profile (workflow/profiles/default:
# config file, greedy scheduler, rerun-incomplete, show-failed-logs) is applied on top
# of this one. Each rule asks for its own runtime, mem_mb and threads, scaled with
# chunk_size and the cost of one evaluation (bdpd/pipeline/resources.py); see
# "Running on a SLURM cluster" in README.md. Keys marked ADAPT are site-specific.

executor: slurm

# Job limits: at most 100 SLURM jobs queued or running at once, submitted at most
# 10 per second, and at most 2 status queries per second to slurmctld. A study has
# ceil(evaluations / chunk_size) evaluation jobs (config/README.md), plus 5-7 more.
jobs: 100
max-jobs-per-timespan: 10/1s
max-status-checks-per-second: 2

# Seconds to wait for a finished job's outputs to appear on the shared file system
# (NFS/Lustre attribute caches). ADAPT if jobs fail with "MissingOutputException".
latency-wait: 60

# Packing short jobs into fewer SLURM jobs (Snakemake job groups): every job below
# takes seconds to a few minutes, so one queue wait and one Snakemake start-up serve
# several of them. A group job asks for the combined resources of its jobs (CPUs up to
# `cores` of the default profile, runtimes added up). Evaluation jobs, the real work,
# stay one SLURM job per chunk. A failed group job removes the outputs of all its jobs,
# hence gather is not grouped with the analyses: samples.nc, which names the failed
# rows and their errors, survives a failing analysis. Rules not listed here (and names
# of rules that do not exist) are ignored: such a rule runs as its own SLURM job.
groups:
  design: designs          # the design tables of all studies: one job
  gather: gathers          # all studies' samples.nc: one job, after the evaluations
  sobol: post              # a study's analysis and its figures: one job per study
  summary: post
  detection: post
  plots_detection: post
  plots_sobol_pair: post
  plots_sobol_function: post
  plots_summary_pair: post
  plots_summary_function: post
  paper_data: figures       # the paper figures: data and drawing
  paper_draw: figures
group-components:         # how many independent groups one SLURM job may hold
  designs: 100
  gathers: 100
  post: 4                  # up to 4 studies per job
  figures: 100             # the paper figures (`figures` target): one job

# A failing job fails the run (no retries): every evaluation is deterministic, so a
# retry would fail again. Set retries: 1 on clusters with flaky nodes.
retries: 0

default-resources:
  # Fallbacks for a rule without its own values (the paper figure rules).
  runtime: 15            # minutes
  mem_mb: 1000
  # ADAPT: the partition to run in. Unset: the cluster's default partition (the one
  # `sinfo` marks with '*').
  # slurm_partition: "compute"
  # ADAPT: the account (project) charged for the jobs, when the site requires one.
  # Unset: the plugin tries to guess it from `sacct`, else submits without one.
  # slurm_account: "my_project"

# ADAPT (the one key for job accounting): how the plugin learns a job's state.
#   squeue  works on every cluster, with or without job accounting (slurmdbd), as long
#           as finished jobs stay visible for MinJobAge >= 3 x the interval below
#           (`scontrol show config | grep MinJobAge`; the default is 300 s).
#   sacct   needs job accounting; it also reports why a job failed. On a cluster
#           without accounting `sacct` fails and Snakemake waits forever.
slurm-status-command: squeue

# Seconds before the first status check of a submitted job (the plugin's default is
# 40); later checks back off by 10 s up to 180 s while no job finishes.
slurm-init-seconds-before-status-checks: 20
