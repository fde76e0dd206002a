# Issue 12 benchmark: the Sobol study of config/config.yaml (sobol_main) at N = 1024
# (D = 9, first order: 11,264 pairs), alone. Run from the repository root:
#   python benchmarks/bench_workflow.py --configfile benchmarks/sobol_1024.yaml
seed: 20161
chunk_size: 16384                   # the default of config/config.yaml

defaults:
  bridge: {model: beam, span: 10.0, elements: 100, damping_ratio: 0.03}
  vehicle: {speed: 25.0}
  road: {class: A, approach: 100.0, lane_width: 3.6, track: 0.35}
  damage: {depth: 0.2, at: 0.7}
  measurement: {snr_db: null, dt: 0.001}
  inversion: {initial_conditions: "true"}
  wander: {baseline: 0.0, monitoring: 0.0}
  solver: {method: coupled, tol: 0.01}

studies:
  sobol_main:
    design: sobol
    n_base: 1024
    second_order: false
    factors:
      damage.depth: {dist: uniform, low: 0.0, high: 0.5}
      inversion.body_mass: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.axle_mass: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.suspension_stiffness: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.suspension_damping: {dist: normal, mean: 1.0, sd: 0.1}
      inversion.tyre_stiffness: {dist: normal, mean: 1.0, sd: 0.1}
      measurement.snr_db: {dist: uniform, low: 40, high: 80}
      wander.baseline: {dist: blab_litzka}
      wander.monitoring: {dist: blab_litzka}
    outputs: [bdpd_peak, bdpd_at_damage, bdpd_rms, bdpd_error]
