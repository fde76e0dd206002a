# Opt-in detection studies (README "Beyond the paper"), minutes to hours each, laid over
# config/config.yaml (both files: --configfile replaces the default one):
#   snakemake -j2 all --configfile config/config.yaml config/full.yaml
# Hours on 2 cores, not part of the default run.
studies:
  detection:
    pairs: 2000
    healthy_pairs: 2000
    chunk_size: 2000
  detection_passes:                 # how many passes overcome wander? (README's numbers)
    design: detection
    depths: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
    pairs: 100
    passes: [1, 4, 16, 64]
    detectors: [bdpd_peak, scan, mahalanobis, oracle_matched]
    uncertainty: {truck_sd: 0.1, wander_sigma: 0.25}
    measurement: {snr_db: 60.0}
    chunk_size: 400
  detection_passes_long:            # the same question, 400 campaigns up to 256 passes
    design: detection
    depths: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
    pairs: 400
    passes: [1, 4, 16, 64, 256]
    detectors: [bdpd_peak, scan, mahalanobis, oracle_matched]
    uncertainty: {truck_sd: 0.1, wander_sigma: 0.25}
    measurement: {snr_db: 60.0}
    chunk_size: 400
  detection_field:                  # what the owner faces (README's numbers): a crack at
    # 0.3 L, a model 2 % off in EI that also changes 2 % between visits, 4 roads, every
    # pass entering from a 100 m lead-in, inverted from rest with the approach drift
    # removal (17 min of evaluation on 2 busy cores)
    design: detection
    depths: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
    pairs: 60
    passes: [4, 16, 64]
    roads: 4
    damage_at: 0.3
    detectors: [bdpd_peak, scan, mahalanobis, oracle_matched]
    uncertainty:
      truck_sd: 0.1
      wander_sigma: 0.25
      bridge_stiffness: {mean: 0.98, sd: 0.02, per: state}
    measurement: {snr_db: 60.0}
    road: {lead_in: 100.0}
    inversion: {initial_conditions: zero, drift_removal: approach}
    chunk_size: 360
  detection_owner:                  # crack anywhere in [0.2, 0.8] L, 8 roads
    design: detection
    depths: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
    pairs: 200
    passes: [16, 64]
    roads: 8
    damage_at: {low: 0.2, high: 0.8}
    detectors: [bdpd_peak, scan, mahalanobis, oracle_matched]
    uncertainty:
      truck_sd: 0.1
      wander_sigma: 0.25
      bridge_stiffness: {mean: 1.0, sd: 0.03, per: state}
      bridge_mass: {mean: 1.0, sd: 0.02, per: campaign}
    measurement: {snr_db: 60.0}
    road: {lead_in: 100.0}
    inversion: {initial_conditions: zero, drift_removal: approach}
    chunk_size: 200
  # Issue 14: the articulated 5-axle truck (VBI-2D's values) against the quarter car in
  # the same campaigns (README "Beyond the paper", vehicles): axle-averaged BDPD
  det_quarter_car:                  # the names seed the studies: as run for the README
    design: detection
    depths: [0.0, 0.1, 0.2, 0.3]
    pairs: 100
    passes: [1, 4, 16]
    detectors: [bdpd_peak, scan, mahalanobis]
    uncertainty: {truck_sd: 0.1, wander_sigma: 0.25}
    measurement: {snr_db: 60.0}
    chunk_size: 400
  det_truck:
    design: detection
    depths: [0.0, 0.1, 0.2, 0.3]
    pairs: 100
    passes: [1, 4, 16]
    detectors: [bdpd_peak, scan, mahalanobis]
    uncertainty: {truck_sd: 0.1, wander_sigma: 0.25}
    measurement: {snr_db: 60.0}
    vehicle: {model: articulated_5axle}
    chunk_size: 400
  # Issue 18: positioning errors along the road (a declared bridge start N(0, 3 m) per
  # pass, a phone's GNSS) in the same campaigns, unregistered and registered onto the
  # first healthy pass (README "Beyond the paper", positioning), against correctly
  # placed passes. No wander: on the isotropic carpet passes more than ~0.4 m apart
  # do not register with confidence (docs/registration.md), so wander and registration
  # are not combined here. road.exit covers the bridge for a pass declared short.
  det_chainage_exact:
    design: detection
    depths: [0.0, 0.1, 0.2, 0.3]
    pairs: 100
    passes: [1, 4]
    detectors: [bdpd_peak, scan, mahalanobis]
    uncertainty: {truck_sd: 0.1, wander_sigma: null}
    measurement: {snr_db: 60.0}
    road: {exit: 15.0}
    chunk_size: 400
  det_chainage_none:
    design: detection
    depths: [0.0, 0.1, 0.2, 0.3]
    pairs: 100
    passes: [1, 4]
    detectors: [bdpd_peak, scan, mahalanobis]
    uncertainty: {truck_sd: 0.1, wander_sigma: null}
    measurement: {snr_db: 60.0, chainage_error_sd: 3.0}
    road: {exit: 15.0}
    chunk_size: 400
  det_chainage_registered:
    design: detection
    depths: [0.0, 0.1, 0.2, 0.3]
    pairs: 100
    passes: [1, 4]
    detectors: [bdpd_peak, scan, mahalanobis]
    uncertainty: {truck_sd: 0.1, wander_sigma: null}
    measurement:
      snr_db: 60.0
      chainage_error_sd: 3.0
      registration: approach
      registration_max_shift: 20.0
    road: {exit: 15.0}
    chunk_size: 400
