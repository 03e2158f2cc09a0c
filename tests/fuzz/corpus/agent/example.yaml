sequence: [r1, r4]
agent:
  replan_period_s: 0.2
  guide_period_s: 1.0
  horizon_m: 3.0
  astar: {eps: 1.5, max_expansions: 100000}
  velocity: {c_s: 50, c_stop: 200, gamma_min: 0.3, v_max_mps: 1.5}
  region_state: {policy: k_of_n, k: 2, visit_rule: dwell, dwell_s: 1, max_comm_wait_s: 5}
  dynamic_layer: {beta: 200, alpha: 5, r_ins_m: 0.25, r_inf_m: 1.0, window: 5}
  dynamic_update: {clear_by_raycast: true, decay_s: 2}
  local_map: {resolution_m: 0.1, size_xy: 64, size_z: 16}
  structural: {max_cells: 1000000, region_kind_cost: {corridor: 0, hall: 1}}
