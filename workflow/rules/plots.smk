# The figures of each study, all in one job per study: one rule plots_<set> per entry
# of bdpd.pipeline.targets.PLOT_SETS (detection, Sobol or summary studies, of pairs or
# of a test function), each drawing its kinds of bdpd.pipeline.targets.PLOTS (the
# dataset each draws, the bdpd.plots function, the images and their report entries).


def studies_of_set(plot_set):
    """The config's studies drawn by rule plots_<plot_set> (a wildcard constraint)."""
    names = [n for n, spec in SPECS.items() if targets.plot_set_of(spec) == plot_set]
    return "|".join(names) or "NO_STUDY"


def plot_set_inputs(plot_set):
    """The datasets the kinds of a set draw, by name (results/{study}/<name>.nc)."""
    sources = dict.fromkeys(
        targets.PLOTS[k].source for k in targets.PLOT_SETS[plot_set]
    )
    return {name: targets.result_path("{study}", f"{name}.nc") for name in sources}


def plot_set_outputs(plot_set):
    """The images of a set, each a report entry with its caption."""
    return {
        targets.plot_output_key(kind, figure): report(
            targets.figure_path("{study}", figure),
            caption=f"../report/{figure.stem}.rst",
            category=targets.PLOTS[kind].category,
            subcategory="{study}",
            labels={"study": "{study}", "figure": figure.label},
        )
        for kind in targets.PLOT_SETS[plot_set]
        for figure in targets.PLOTS[kind].figures
    }


def plot_set_params(plot_set):
    """The kinds drawn, the rerun triggers and what the captions quote."""
    kinds = targets.PLOT_SETS[plot_set]
    params = {
        "kinds": list(kinds),
        "code": DRAWING_VERSION,
        "evaluations": study_evaluations,
        "seed": config["seed"],
    }
    if any(targets.PLOTS[k].needs_study for k in kinds):
        params["study"] = study_json
    return params


for _set in targets.PLOT_SETS:

    rule:
        name:
            f"plots_{_set}"
        input:
            **plot_set_inputs(_set),
        output:
            **plot_set_outputs(_set),
        log:
            "logs/{study}/plots.log",
        wildcard_constraints:
            study=studies_of_set(_set),
        conda:
            "../envs/bdpd.yaml"
        threads: 1
        resources:
            runtime=post_runtime,
            mem_mb=post_mem_mb,
        params:
            **plot_set_params(_set),
        script:
            "../scripts/plot.py"
