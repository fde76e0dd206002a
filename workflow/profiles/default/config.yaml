# Default profile, picked up automatically for this workflow (`--workflow-profile none`
# turns it off). Only settings that suit any machine belong here.
cores: 2                 # overridden by -j/--cores on the command line
scheduler: greedy        # the ILP scheduler is slow for many jobs (conventions.md §1.4)
rerun-incomplete: true   # a killed run restarts the jobs it left unfinished
printshellcmds: false
keep-going: false
show-failed-logs: true
configfile: config/config.yaml   # replaced by --configfile on the command line
