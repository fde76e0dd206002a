$schema: "https://json-schema.org/draft/2020-12/schema"
title: bdpd workflow configuration
description: >
  Root seed, job granularity, the default scenario and the named studies. Every
  scenario key has the default of bdpd.scenario.DEFAULTS (a test keeps them equal).
  Cross-field checks (factor paths, distribution parameters, n_base a power of 2,
  wheel on the deck) are done by bdpd.study.validate_study before any job runs.
type: object
additionalProperties: false
properties:
  seed:
    description: Root seed of every random draw (designs, road carpets, noise, bootstrap); SeedSequence streams are spawned from it per study.
    type: integer
    minimum: 1
    default: 20161
  chunk_size:
    description: Design rows evaluated per job (coarse jobs amortise ~0.3 s of Snakemake and import overhead per job).
    type: integer
    minimum: 1
    default: 128
  defaults:
    description: The default scenario; studies override any of its keys.
    type: object
    additionalProperties: false
    default: {}
    properties:
      bridge:
        type: object
        additionalProperties: false
        default: {}
        description: Bridge model (paper Table 2 sections; E = 35 GPa, rho = 2400 kg/m3).
        properties:
          model: {description: "beam (Euler-Bernoulli FE) or plate (Kirchhoff ACM plate FE).", enum: [beam, plate], default: beam}
          span: {description: "Span L [m]; 10, 20 or 30 (Table 2).", type: number, exclusiveMinimum: 0, default: 10.0}
          elements: {description: "Elements along the span (beam: 100 in the paper; plate: elements along x).", type: integer, minimum: 1, default: 100}
          elements_y: {description: "Plate elements across the width.", type: integer, minimum: 1, default: 10}
          damping_ratio: {description: "Rayleigh damping ratio fitted on modes 1-2 (unverified: not stated in the paper).", type: number, minimum: 0, exclusiveMaximum: 1, default: 0.03}
          poisson: {description: "Poisson ratio of the plate (low confidence).", type: number, minimum: 0, exclusiveMaximum: 0.5, default: 0.2}
          modes: {description: "Modes kept in the bridge model, the rest by a static correction (20: displacement within 1e-6 of the full FE model); null = all modes.", type: [integer, "null"], minimum: 1, default: 20}
      vehicle:
        type: object
        additionalProperties: false
        default: {}
        description: The true quarter car (paper Fig. 1; defaults UNVERIFIED, Table 1 missing) and its speed.
        properties:
          body_mass: {description: "m_b [kg] (unverified).", type: number, exclusiveMinimum: 0, default: 16200.0}
          axle_mass: {description: "m_s [kg] (unverified).", type: number, exclusiveMinimum: 0, default: 700.0}
          suspension_stiffness: {description: "k_b [N/m] (unverified).", type: number, exclusiveMinimum: 0, default: 400000.0}
          suspension_damping: {description: "c_b [N s/m] (unverified).", type: number, minimum: 0, default: 10000.0}
          tyre_stiffness: {description: "k_s [N/m] (unverified).", type: number, exclusiveMinimum: 0, default: 1750000.0}
          speed: {description: "Vehicle speed [m/s] (paper 25).", type: number, exclusiveMinimum: 0, default: 25.0}
      road:
        type: object
        additionalProperties: false
        default: {}
        description: Road carpet (ISO 8608) over approach and bridge; one realisation per study.
        properties:
          class: {description: "ISO 8608 class A-H, or smooth (no roughness).", enum: [smooth, A, B, C, D, E, F, G, H], default: A}
          gd_n0: {description: "G_d(n0) [m3] overriding the class's geometric mean; null = class value.", type: [number, "null"], exclusiveMinimum: 0, default: null}
          approach: {description: "Approach length before the bridge [m] (paper 100).", type: number, minimum: 0, default: 100.0}
          lane_width: {description: "Width of the carpet [m], from the deck edge (paper 3.6).", type: number, exclusiveMinimum: 0, default: 3.6}
          track: {description: "Nominal wheel path as a fraction of the deck width B from its edge (paper 0.35).", type: number, minimum: 0, maximum: 1, default: 0.35}
          carpet: {description: "Transverse coherence model of the carpet (bdpd.road.COHERENCE_MODELS).", enum: [cebon_isotropic, fully_correlated, uncorrelated], default: cebon_isotropic}
          spacing: {description: "Longitudinal sample spacing of the road [m].", type: number, exclusiveMinimum: 0, default: 0.05}
      damage:
        type: object
        additionalProperties: false
        default: {}
        description: Sinha crack of the monitoring pass's bridge (the baseline bridge is healthy).
        properties:
          depth: {description: "Crack depth as a fraction of H, 0 <= depth < 1 (x % damage = x/100).", type: number, minimum: 0, exclusiveMaximum: 1, default: 0.0}
          at: {description: "Crack position as a fraction of the span (paper 0.7).", type: number, minimum: 0, maximum: 1, default: 0.7}
          width: {description: "Plate damage band: full, third-K, tenth-K, thirtieth-K or Y0:Y1 [m]; beams take full only.", type: string, default: full}
      measurement:
        type: object
        additionalProperties: false
        default: {}
        description: Sampling and sensor noise.
        properties:
          snr_db: {description: "Signal-to-noise ratio [dB] of both accelerometers; null = no noise (paper 60).", type: [number, "null"], default: null}
          dt: {description: "Time step and sampling interval [s].", type: number, exclusiveMinimum: 0, default: 0.001}
      inversion:
        type: object
        additionalProperties: false
        default: {}
        description: The vehicle model of the inversion as multipliers of the true properties (paper §7.3), and its initial conditions.
        properties:
          body_mass: {description: "Multiplier of m_b.", type: number, exclusiveMinimum: 0, default: 1.0}
          axle_mass: {description: "Multiplier of m_s.", type: number, exclusiveMinimum: 0, default: 1.0}
          suspension_stiffness: {description: "Multiplier of k_b.", type: number, exclusiveMinimum: 0, default: 1.0}
          suspension_damping: {description: "Multiplier of c_b.", type: number, exclusiveMinimum: 0, default: 1.0}
          tyre_stiffness: {description: "Multiplier of k_s.", type: number, exclusiveMinimum: 0, default: 1.0}
          initial_conditions:
            description: "true (measured start state), zero (paper §7.2), or {displacement: m, velocity: m/s} errors."
            default: "true"
            anyOf:
              - enum: ["true", "zero"]
              - type: object
                additionalProperties: false
                properties:
                  displacement: {type: number, description: "Error of both initial displacements [m].", default: 0.0}
                  velocity: {type: number, description: "Error of both initial velocities [m/s].", default: 0.0}
      wander:
        type: object
        additionalProperties: false
        default: {}
        description: Transverse offsets [m] of each pass from the nominal track (vary them with the blab_litzka distribution).
        properties:
          baseline: {description: "Offset of the baseline pass [m].", type: number, default: 0.0}
          monitoring: {description: "Offset of the monitoring pass [m].", type: number, default: 0.0}
      solver:
        type: object
        additionalProperties: false
        default: {}
        description: Vehicle-bridge interaction solver.
        properties:
          method: {description: "coupled (exact, per step) or iterative (the paper's scheme).", enum: [coupled, iterative], default: coupled}
          tol: {description: "Relative tolerance of the iterative solver (paper 1 %).", type: number, exclusiveMinimum: 0, default: 0.01}
  studies:
    description: Named studies; each names a design and the scenario paths it varies (see config/README.md).
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      minProperties: 1
      required: [design]
      additionalProperties: false
      properties:
        bridge: {description: "Overrides of defaults.bridge for this study.", type: object}
        vehicle: {description: "Overrides of defaults.vehicle.", type: object}
        road: {description: "Overrides of defaults.road.", type: object}
        damage: {description: "Overrides of defaults.damage.", type: object}
        measurement: {description: "Overrides of defaults.measurement.", type: object}
        inversion: {description: "Overrides of defaults.inversion.", type: object}
        wander: {description: "Overrides of defaults.wander.", type: object}
        solver: {description: "Overrides of defaults.solver.", type: object}
        design: {description: "cartesian, monte_carlo, sobol or detection.", enum: [cartesian, monte_carlo, sobol, detection]}
        levels: {description: "cartesian: {path: [values]}.", type: object, minProperties: 1}
        replicates: {description: "cartesian: repetitions of each level combination (noise realisations); default 1.", type: integer, minimum: 1}
        samples: {description: "monte_carlo: number of draws.", type: integer, minimum: 1}
        factors: {description: "monte_carlo / sobol: {path: {dist: ..., parameters}}.", type: object, minProperties: 1}
        n_base: {description: "sobol: base sample size N, a power of 2; evaluations N (D + 2), or N (2 D + 2) with second_order.", type: integer, minimum: 2}
        second_order: {description: "sobol: also compute second-order indices; default false.", type: boolean}
        num_resamples: {description: "sobol: bootstrap resamples for the CIs; default 200.", type: integer, minimum: 10}
        outputs: {description: "Scalar outputs to analyse.", type: array, minItems: 1, items: {type: string}}
        realisations: {description: "Noise realisations: per_sample (independent per row) or common (same for all rows; required for sobol).", enum: [common, per_sample]}
        model: {description: "pair (the bdpd pair of passes, default) or ishigami (test hook).", enum: [pair, ishigami]}
        chunk_size: {description: "Rows per evaluation job of this study (default: the global chunk_size).", type: integer, minimum: 1}
        depths: {description: "detection: crack depths of the campaigns; must include 0 (healthy vs healthy = false alarms).", type: array, minItems: 2, items: {type: number}}
        pairs: {description: "detection: campaigns per depth and number of passes.", type: integer, minimum: 1}
        passes: {description: "detection: numbers of passes per state to compare (each averaged).", type: array, minItems: 1, items: {type: integer, minimum: 1}}
        false_alarm_rate: {description: "detection: false-alarm rate the threshold is set for (default 0.05).", type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        pod_target: {description: "detection: POD defining the minimum detectable depth (default 0.9).", type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        bootstrap: {description: "detection: bootstrap resamples for the CIs (default 200).", type: integer, minimum: 10}
        signature_depth: {description: "detection: crack depth of the matched-filter signature (default 0.2).", type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        uncertainty:
          description: "detection: random draws per campaign."
          type: object
          additionalProperties: false
          properties:
            truck_sd: {description: "sigma of the N(1, sd^2) multipliers of the inversion truck (default 0.1; 0 = exact).", type: number, minimum: 0}
            wander_sigma: {description: "Blab-Litzka sigma [m] of each pass's offset (default 0.25; null = nominal track).", type: [number, "null"], exclusiveMinimum: 0}
            coverage: {description: "central probability of the offsets (default 0.987).", type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
required: [seed, studies]
