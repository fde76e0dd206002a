# Default studies of `snakemake -j2 all`. Every key is documented in config/README.md
# and in workflow/schemas/config.schema.yaml; unknown keys are rejected.
seed: 20161
chunk_size: 16384                   # rows per job: start-up (~2 s) small against the rows (~1 ms each)

defaults:
  bridge: {model: beam, span: 10.0, elements: 100, damping_ratio: 0.03}
  vehicle: {speed: 25.0}            # quarter-car properties: unverified defaults
  road: {class: A, approach: 100.0, lane_width: 3.6, track: 0.35}
  damage: {depth: 0.2, at: 0.7}
  measurement: {snr_db: null, dt: 0.001}
  inversion: {initial_conditions: "true"}
  wander: {baseline: 0.0, monitoring: 0.0}
  solver: {method: coupled, tol: 0.01}

studies:
  beam_damage:                      # paper Fig. 7: BDPD vs damage for the three spans
    design: cartesian
    levels:
      bridge.span: [10, 20, 30]
      damage.depth: [0.0, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45, 0.50]

  truck_error:                      # paper Fig. 14, as Monte Carlo: 10 % sigma on all five
    design: monte_carlo
    samples: 200
    factors:
      inversion.body_mass: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.axle_mass: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.suspension_stiffness: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.suspension_damping: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.tyre_stiffness: {dist: normal, mean: 1.0, sd: 0.1}

  noise:                            # paper §7.1: realisations of sensor noise per SNR
    design: cartesian
    replicates: 50
    levels:
      measurement.snr_db: [40.0, 50.0, 60.0, 70.0, 80.0]

  wander:                           # paper Fig. 17: each pass at its own transverse position
    design: monte_carlo
    samples: 200
    factors:
      wander.baseline: {dist: blab_litzka, sigma: 0.25}
      wander.monitoring: {dist: blab_litzka, sigma: 0.25}

  sobol_main:                       # global sensitivity over every uncertainty source
    # initial conditions: errors of the entry state the inversion assumes, sd 5 mm and
    # 0.05 m/s per pass (the sd of the state a vehicle enters the record in after a
    # 100 m class A lead-in: 9 / 2 mm and 0.037 / 0.084 m/s, body / axle, 30 roads)
    design: sobol
    n_base: 256
    second_order: false
    factors: &sobol_main_factors
      damage.depth: {dist: uniform, low: 0.0, high: 0.5}
      inversion.body_mass: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.axle_mass: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.suspension_stiffness: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.suspension_damping: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.tyre_stiffness: {dist: normal, mean: 1.0, sd: 0.1}
      measurement.snr_db: {dist: uniform, low: 40, high: 80}
      wander.baseline: {dist: blab_litzka}
      wander.monitoring: {dist: blab_litzka}
      inversion.baseline_displacement_error: {dist: normal, mean: 0.0, sd: 0.005}
      inversion.monitoring_displacement_error: {dist: normal, mean: 0.0, sd: 0.005}
      inversion.baseline_velocity_error: {dist: normal, mean: 0.0, sd: 0.05}
      inversion.monitoring_velocity_error: {dist: normal, mean: 0.0, sd: 0.05}
    outputs: [bdpd_peak, bdpd_at_damage, bdpd_rms, bdpd_error]

  sobol_main_drift:                 # sobol_main with the approach drift removal
    design: sobol
    n_base: 128
    second_order: false
    inversion: {drift_removal: approach}
    factors: *sobol_main_factors
    outputs: [bdpd_peak, bdpd_at_damage, bdpd_rms, bdpd_error]

  # Detection (README "Beyond the paper"): every campaign has three independent
  # healthy sets (fit the detectors / set the threshold / measure false alarms) and
  # damaged campaigns for POD only. Blind detectors see the BDPD and the nominal
  # models; oracle_matched knows the true crack and bridge (a bound, not a method).
  # How many passes overcome wander (detection_passes) and what the owner faces
  # (detection_field) are in config/full.yaml (minutes each, not part of the default
  # run): --configfile config/config.yaml config/full.yaml.
  detection:                        # beyond the paper: POD and false alarms, single passes
    design: detection
    depths: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
    pairs: 300                      # damaged campaigns per depth; 3 x 300 healthy
    passes: [1]
    detectors: [bdpd_peak, scan, mahalanobis, oracle_matched]
    false_alarm_rate: 0.05
    pod_target: 0.9
    uncertainty: {truck_sd: 0.1, wander_sigma: 0.25}
    measurement: {snr_db: 60.0}
    chunk_size: 1200

  # --------------------------------------------------------------------------------
  bearing_vs_crack:                 # beyond the paper: a bearing's signature vs a crack's
    # two continuous 10 m spans on elastomeric bearings (5e9 N/m; YAML needs 5.0e+9): no damage, a 20 %
    # crack in span 1 at 0.7 of it, the middle bearing softened to half, or both;
    # results/bearing_vs_crack/figures/bdpd_curves.png draws the four BDPD signatures
    design: cartesian
    bridge: {supports: [0, 10, 20], support_stiffness: [5.0e+9, 5.0e+9, 5.0e+9]}
    road: {approach: 20.0}
    damage: {bearing: 2}
    levels:
      damage.depth: [0.0, 0.2]
      damage.bearing_stiffness: [5.0e+9, 2.5e+9]

  vehicles:                         # beyond the paper: quarter car vs half car vs 5-axle truck
    # each multi-axle pass gives one AP per axle (the tridem: one per group); outputs
    # are those of the axle-averaged BDPD; 60 dB noise, 20 realisations per cell
    design: cartesian
    replicates: 20
    measurement: {snr_db: 60.0}
    levels:
      vehicle.model: [quarter_car, half_car, articulated_5axle]
      damage.depth: [0.0, 0.2]

  sobol_truck:                      # beyond the paper: which property errors of a 5-axle truck matter
    design: sobol
    n_base: 64
    vehicle: {model: articulated_5axle}
    factors:
      inversion.body_mass: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.body_pitch_inertia: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.axle_mass: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.suspension_stiffness: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.suspension_damping: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.tyre_stiffness: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.tyre_damping: {dist: normal, mean: 1.0, sd: 0.1}
    outputs: [bdpd_peak, bdpd_at_damage, bdpd_error]

  # Paper figures (`snakemake -j2 figures` -> results/paper/figNN.{png,svg,nc}; see
  # docs/reproduction.md). The figure rules (workflow/rules/figures.smk) find their
  # studies by name (study X, else paper_X): Fig. 5/6, 7 and 13 come from beam_damage
  # above, Fig. 14 from truck_error above (band over its trucks; its first truck at
  # beam_damage's depths), the others from the paper_* studies below. Studies named
  # paper_* are shown by their figures only: `all` builds their samples but not the
  # per-study summaries (`snakemake results/paper_plate/summary.nc` still can).
  # Plate damage bands count from the deck edge the 0.35 B track is measured from;
  # the paper counts from the other edge (README "Plate bridge"), so its first / mid
  # / last third are third-3 / third-2 / third-1 here, its first / mid / last tenth
  # tenth-10 / tenth-5 / tenth-1.
  paper_plate:                      # Fig. 9 (full width), 10 (B/3) and 11 (B/10) on the plates
    design: cartesian
    bridge: {model: plate, elements: 20}   # the paper's 10 x 20 mesh (20 along the span)
    chunk_size: 77                  # one job per span: its healthy crossing built once
    levels:
      bridge.span: [10, 20, 30]     # Figs. 10-11 show 10 m; the paper's 20, 30 m "similar"
      damage.width: [full, third-3, third-2, third-1, tenth-10, tenth-5, tenth-1]
      damage.depth: [0.0, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45, 0.50]

  paper_noise_beam:                 # Fig. 12a: 60 dB noise, 10 m beam; band over replicates
    design: cartesian
    replicates: 50
    measurement: {snr_db: 60.0}
    levels:
      damage.depth: [0.0, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45, 0.50]

  paper_noise_plate:                # Fig. 12b-c: 60 dB noise, 10 m plate, narrow cracks
    design: cartesian
    bridge: {model: plate, elements: 20}   # the paper's 10 x 20 mesh (20 along the span)
    measurement: {snr_db: 60.0}
    replicates: 50
    chunk_size: 550                 # one job per band: each crossing built once
    levels:
      damage.width: [thirtieth-30, tenth-10]  # B/30 at the far edge (12b as captioned: a variant); first tenth (12c)
      damage.depth: [0.0, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45, 0.50]

  paper_noise_third:                # Fig. 12b as the text reads it: B/3 over the first third
    design: cartesian
    bridge: {model: plate, elements: 20}   # the paper's 10 x 20 mesh (20 along the span)
    measurement: {snr_db: 60.0}
    replicates: 50
    chunk_size: 550
    levels:
      damage.width: [third-3]
      damage.depth: [0.0, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45, 0.50]

  paper_wander:                     # Fig. 15-17: 10 m plate, each pass at its own position
    design: monte_carlo
    bridge: {model: plate, elements: 20}   # the paper's 10 x 20 mesh (20 along the span)
    damage: {depth: 0.2}
    samples: 100                    # each pass at its own position: the plate's modes
    chunk_size: 100                 # sampled along its track (two bridges per job)
    factors:
      wander.baseline: {dist: blab_litzka, sigma: 0.25}   # sigma unverified
      wander.monitoring: {dist: blab_litzka, sigma: 0.25}
