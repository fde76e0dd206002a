# Helpers of campaign.smk: the manifest of --config campaign=..., validated when the
# workflow is parsed (a bad manifest fails before any job), and the rule inputs.
from bdpd import campaign as _campaign_module

CAMPAIGN = None
if config.get("campaign"):
    CAMPAIGN = _campaign_module.load_manifest(config["campaign"])


def campaign_dir():
    if CAMPAIGN is None:
        raise ValueError(
            "target campaign: give the manifest with --config campaign=path/manifest.yaml"
        )
    return f"results/campaigns/{CAMPAIGN.name}"


def campaign_inputs(wildcards):
    """The manifest, its vehicle file and its pass files."""
    campaign_dir()
    return {
        "manifest": str(CAMPAIGN.path),
        "files": [str(f) for f in _campaign_module.input_files(CAMPAIGN)[1:]],
    }
