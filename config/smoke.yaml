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
    scan: {positions: 19}
    chunk_size: 40
    measurement: {snr_db: 60.0}
  smoke_detection_chainage:         # positioning errors registered (issue 18)
    design: detection
    depths: [0.0, 0.3]
    pairs: 4
    passes: [2]
    bootstrap: 10
    scan: {positions: 9}
    detectors: [bdpd_peak, scan]
    uncertainty: {truck_sd: 0.1, wander_sigma: null}
    measurement:
      snr_db: 60.0
      chainage_error_sd: 1.0
      registration: approach
      registration_max_shift: 5.0
    road: {exit: 15.0}
    chunk_size: 16                  # one job: the workflow tests stay short
  smoke_vehicles:
    design: cartesian
    levels:
      vehicle.model: [quarter_car, half_car, articulated_5axle]
  # Small versions of the paper-figure studies (config/config.yaml, "Paper figures"),
  # so that `snakemake figures` runs every figure rule: few depths and replicates, a
  # coarse plate (10 x 4 elements), the short approach of the defaults above. The
  # figures take beam_damage and truck_error as paper_beam_damage / paper_truck_error
  # here: paper_* studies skip the per-study summaries, which keeps the run short.
  paper_beam_damage:
    design: cartesian
    chunk_size: 64
    levels:
      bridge.span: [10, 20, 30]
      damage.depth: [0.0, 0.25, 0.5]
  paper_truck_error:
    design: monte_carlo
    samples: 6
    factors:
      inversion.body_mass: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.axle_mass: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.suspension_stiffness: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.suspension_damping: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.tyre_stiffness: {dist: normal, mean: 1.0, sd: 0.1}
  paper_plate:
    design: cartesian
    bridge: {model: plate, elements: 10, elements_y: 4}
    chunk_size: 64
    levels:
      bridge.span: [10, 20, 30]
      damage.width: [full, third-3, third-2, third-1, tenth-10, tenth-5, tenth-1]
      damage.depth: [0.0, 0.5]
  paper_noise_beam:
    design: cartesian
    replicates: 3
    measurement: {snr_db: 60.0}
    chunk_size: 64
    levels:
      damage.depth: [0.0, 0.25, 0.5]
  paper_noise_plate:
    design: cartesian
    bridge: {model: plate, elements: 10, elements_y: 4}
    measurement: {snr_db: 60.0}
    replicates: 3
    chunk_size: 64
    levels:
      damage.width: [thirtieth-30, tenth-10]
      damage.depth: [0.0, 0.5]
  paper_noise_third:
    design: cartesian
    bridge: {model: plate, elements: 10, elements_y: 4}
    measurement: {snr_db: 60.0}
    replicates: 3
    chunk_size: 64
    levels:
      damage.width: [third-3]
      damage.depth: [0.0, 0.5]
  paper_wander:
    design: monte_carlo
    bridge: {model: plate, elements: 10, elements_y: 4}
    damage: {depth: 0.2}
    samples: 6
    chunk_size: 64
    factors:
      wander.baseline: {dist: blab_litzka}
      wander.monitoring: {dist: blab_litzka}
