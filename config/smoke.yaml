# Tiny configuration that exercises every rule and design type in well under 2 minutes
# (tests and CI): snakemake -j2 all --configfile config/smoke.yaml
seed: 7
chunk_size: 8
defaults:
  bridge: {model: beam, span: 10.0, elements: 40}
  road: {class: A, approach: 20.0}
  damage: {depth: 0.2}
studies:
  smoke_cartesian:
    design: cartesian
    replicates: 2
    levels:
      damage.depth: [0.0, 0.2]
      measurement.snr_db: [80.0, 60.0]
  smoke_monte_carlo:
    design: monte_carlo
    samples: 6
    factors:
      inversion.body_mass: {dist: normal, mean: 1.0, sd: 0.1}
      wander.monitoring: {dist: blab_litzka}
  smoke_sobol:
    design: sobol
    n_base: 8
    factors:
      damage.depth: {dist: uniform, low: 0.0, high: 0.5}
      inversion.tyre_stiffness: {dist: normal, mean: 1.0, sd: 0.1}
    outputs: [bdpd_peak, bdpd_error]
    num_resamples: 50
  smoke_detection:
    design: detection
    depths: [0.0, 0.3]
    pairs: 20
    passes: [1, 2]
    bootstrap: 20
    chunk_size: 40
    measurement: {snr_db: 60.0}
