# Helpers of the paper-figure rules (figures.smk): which figures the config can draw,
# their inputs, outputs and parameters, and the targets of `all` and `figures`.
from bdpd.paper_figures import FIGURES as PAPER_FIGURES
from bdpd.paper_figures import study_name

PAPER_DIR = "results/paper"


def paper_study(role):
    """The config's study for a role of a figure: ``role`` or ``paper_<role>``."""
    return study_name(role, STUDIES)


def paper_enabled(fig):
    """Whether the config defines every study figure ``fig`` is drawn from."""
    return all(paper_study(role) for role in PAPER_FIGURES[fig].uses)


def paper_figure_targets():
    return [
        f"{PAPER_DIR}/{fig}.{ext}"
        for fig in PAPER_FIGURES
        if paper_enabled(fig)
        for ext in ("png", "svg", "nc")
    ]


def all_targets():
    """Targets of all: every study's outputs (common.smk), except that studies named
    paper_* contribute their samples only (their figures are the paper's), and the
    paper figures."""
    out = []
    for name in STUDIES:
        if name.startswith("paper_"):
            out.append(f"results/{name}/samples.nc")
        else:
            out += study_outputs(name)
    return out + paper_figure_targets()


def paper_inputs(fig):
    if not paper_enabled(fig):
        return {}
    return {
        key: f"results/{paper_study(role)}/{kind}.nc"
        for key, role, kind in PAPER_FIGURES[fig].inputs
    }


def paper_outputs(fig):
    spec = PAPER_FIGURES[fig]
    return {
        "png": report(
            f"{PAPER_DIR}/{fig}.png",
            caption=f"../report/paper/{fig}.rst",
            category="Paper figures",
            labels={"figure": f"Fig. {spec.paper}", "shows": spec.title},
        ),
        "svg": f"{PAPER_DIR}/{fig}.svg",
        "nc": f"{PAPER_DIR}/{fig}.nc",
    }


def paper_params(fig):
    """Figure id, the definitions of its studies and the defaults (rerun triggers),
    root seed and code version."""
    names = [paper_study(role) for role in PAPER_FIGURES[fig].uses]
    return {
        "figure": fig,
        "studies": json.dumps(
            {
                "studies": {name: STUDIES[name] for name in names if name},
                "defaults": config["defaults"],
            },
            sort_keys=True,
        ),
        "seed": config["seed"],
        "code": f"{CODE_VERSION}/{DRAWING_VERSION}",
    }
