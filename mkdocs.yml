site_name: formflight
site_description: Satellite formation-flying GNC simulator and flight-software workbench
docs_dir: docs
site_dir: site
strict: true
# A page missing from the nav is a warning, so --strict catches a new model page left out.
validation:
  nav:
    omitted_files: warn
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
nav:
  - Home: index.md
  - Scenarios: scenarios.md
  - Frames: frames.md
  - Units: units.md
  - Monte Carlo: montecarlo.md
  - Validation:
      - validation.md
      - validation/foundation_and_relative_motion.md
      - validation/cluster_navigation.md
      - validation/fiona_station_keeping.md
      - validation/fiona_navigation.md
      - validation/reconfiguration.md
      - validation/canx45_mission.md
      - validation/scenarios_and_results.md
      - validation/truth_world.md
  - Performance: performance.md
  - Design decisions: design_decisions.md
  - Models:
      - models/atmospheric_drag.md
      - models/attitude_prediction.md
      - models/attitude_dynamics.md
      - models/carrier_phase_relative_navigation.md
      - models/clohessy_wiltshire.md
      - models/cluster_navigation.md
      - models/drag.md
      - models/earth_orientation.md
      - models/formation_ekf.md
      - models/fuel_aware_guidance.md
      - models/gnss_receiver.md
      - models/gps_measurements.md
      - models/gps_outages.md
      - models/gravity_field.md
      - models/hill_frame_rotation.md
      - models/integrators.md
      - models/kepler_elements.md
      - models/lqr_station_keeping.md
      - models/mission_sequencer.md
      - models/multi_arc_correction.md
      - models/multirate_scheduler.md
      - models/natural_formations.md
      - models/oem_export.md
      - models/potential_field.md
      - models/pwm_thrusting.md
      - models/reconfiguration_maneuvers.md
      - models/reconfiguration_stm.md
      - models/reference_tracking.md
      - models/reference_trajectories.md
      - models/resource_limits.md
      - models/saturation_station_keeping.md
      - models/solar_radiation_pressure.md
      - models/sun_moon_ephemerides.md
      - models/third_body.md
      - models/thruster.md
      - models/thruster_nozzles.md
      - models/time_scales.md
      - models/tle_start.md
      - models/truth_and_onboard_models.md
      - models/multirate_truth.md
      - models/two_impulse_targeting.md
      - models/yamanaka_ankersen.md
      - models/zonal_gravity.md
  - API reference: api.md
  - Reference:
      - reference/propagation.md
      - reference/relative.md
      - reference/fiona.md
      - reference/maneuvers.md
      - reference/time.md
      - reference/gnss.md
      - reference/scenarios.md
      - reference/montecarlo.md
      - reference/cluster.md
      - reference/figures.md
      - reference/errors.md
