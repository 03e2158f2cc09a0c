sequence: [r1, r4]
agent:
  replan_period_s: 0.2
  guide_period_s: 1.0
  horizon_m: 3.0
  waypoint_spacing_m: 0.5
  max_tracking_error_m: 0.3
  new_data_margin_m: 0.5
  new_data_cost_increase: 0.25
  neighbour_timeout_s: 1.0
  hover_min_s: 0.5
  yaw_min_speed_mps: 0.1
  wall_beta: 20
  wall_alpha: 5
  wall_r_inf_m: 1.0
  structural:
    resolution_m: 0.05
    margin_m: 0.5
    portal_cost: 0
    c_lethal: 254
    max_wall_thickness_m: 0.5
    max_cells: 1000000
    region_kind_cost: {room: 0, corridor: 0, hall: 0, stairwell: 0, elevator: 0, outdoor: 0, other: 0}
  dynamic_layer: {beta: 200, alpha: 5, r_ins_m: 0.25, r_inf_m: 1.0, c_lethal: 254, k_d: 1, k_t: 1, window: 5}
  dynamic_update: {band_below_m: 0.3, band_above_m: 0.3, max_range_m: 8, clear_by_raycast: true, decay_s: 0, neighbour_radius_m: 0.3}
  local_map: {resolution_m: 0.1, size_xy: 64, size_z: 16, uav_radius_m: 0.25, max_distance_m: 3}
  plan_cost: {w_s: 1, w_d: 1, c_n: 1, c_lethal: 254}
  region_state: {policy: all, k: 1, visit_rule: radius, visit_radius_m: 0.5, dwell_s: 2, max_comm_wait_s: 5}
  goal: {c_lethal: 254, portal_sample_step_m: 0.025, task_search_radius_m: 1}
  astar: {eps: 1.5, c_lethal: 254, max_expansions: 100000}
  prune: {cost_tolerance: 0.02, c_lethal: 254}
  smooth: {spacing_m: 0.1, iterations: 30, w_data: 0.02, w_smooth: 0.3, snap_tolerance_m: 0.1, c_lethal: 254}
  velocity: {c_s: 50, c_stop: 200, gamma_min: 0.3, v_max_mps: 1.5, a_max_mps2: 2, v_min_mps: 0.3, a_min_mps2: 0.5, sample_spacing_m: 0.1, lookahead_m: 2}
  optimizer: {lambda_obs: 10000, lambda_soft: 100, lambda_feas: 1000, lambda_var: 10, lambda_wp: 100, lambda_t: 100, d_safe_m: 0.4, d_soft_m: 0.6, samples_per_piece: 8, initial_speed_mps: 1, max_iterations: 30, function_tolerance: 1e-6, gradient_tolerance: 1e-8}
  safety: {emergency_clearance_m: 0.15, max_time_step_s: 0.05, max_space_step_m: 0.025, max_samples: 100000}
