# The Baxter station: one physical robot, so one run at a time. The `baxter` section
# places the table, the spots and the objects in the robot's base frame (see
# diagrams/baxter_config.py for every field); these values are also the built-in defaults.
#   apprentice simulate --scenario scenarios/baxter.yaml --policy optimal
#   apprentice simulate --scenario scenarios/baxter.yaml --policy learn --episodes 3
robot: baxter
runs: 1
runs_per_task: 1
episodes: 3
max_actions_per_episode: 60
seed: 0
baxter:
  time_step: 0.004
  table_top_z: -0.14
  table_center: [0.70, -0.40]
  home: [0.50, -0.44]
  left_zone: [0.60, -0.22]
  right_zone: [0.60, -0.66]
  zone_size: 0.18
  dirt_cells: 4
  clean_fraction: 0.9
  hover_height: 0.16
  planner: RRTConnect
  planning_timeout: 1.0
  speed_fraction: 0.5
  cartesian_speed: 0.15
  suction_tolerance: 0.006
  suction_range: 0.005
  suction_vacuum: 30000.0
  suction_lip_radius: 0.02
  suction_period: 0.012
  wipe_force: 1.0
  wipe_speed: 0.02
  wipe_time: 0.05
  press_force: 4.0
  press_depth: 0.015
  poll_period: 0.05
  realtime_rate: 0.0
  executor_period: 0.012
  diff_ik_period: 0.02
  dirt_period: 0.02
