# The emulated testbed with one wheeled vehicle on loopback: the settings of
# plant_sim, vision_emulator and radio_bridge (see common/config/testbed_config.h).
#   build/bin/clock_master --bind 127.0.0.1:9100 &
#   build/bin/plant_sim --config scripts/scenarios/testbed_wheeled.yaml &
#   build/bin/vision_emulator --config scripts/scenarios/testbed_wheeled.yaml &
#   build/bin/radio_bridge --config scripts/scenarios/testbed_wheeled.yaml &
clock_master: {address: 127.0.0.1:9100}
plant_sim:
  address: 127.0.0.1:9101
  step_s: 0.001          # RK4 at 1 kHz
  truth_hz: 100
  log: plant.csv
  vehicles:
    # (73): the start of the circle experiments
    - {id: 1, model: wheeled, initial_state: [2.051, 0.815, 0, 0, 0], parameter_seed: 1}
vision_emulator:
  address: 127.0.0.1:9102
  rate_hz: 25            # the 9-camera system (section 3.1.3)
  sigma_position_m: 0.002
  sigma_angle_rad: 0.01
  differencing: central
  delay_min_s: 0.02
  delay_max_s: 0.06      # T_SD (41)
  drop_probability: 0.0
  seed: 1
  log: vision.csv
  nodes: [{id: 1, address: 127.0.0.1:9110}]
radio_bridge:
  address: 127.0.0.1:9103
  frame_hz: 50
  dac_bits: 12
  range_min_v: -10
  range_max_v: 10
  rate_limit_v_per_s: 200
  valid_commands_to_arm: 3
  command_timeout_s: 0.25  # T_cmd (2.5 periods)
  latency_s: 0.005
  loss_probability: 0.0
  seed: 1
  log: radio.csv
  channels: [{id: 1, neutral_v: [0, 0]}]
duration_s: 20
seed: 1
fleet:
  rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}  # (58)
  solver: {backend: ipopt}  # docs/ measured it on Ipopt; dense_lm passes its bounds too
  vehicles:
    - {id: 1, role: leader, reference: {type: circle76}}
