# A fault demonstration (docs/PROTOCOL.md, Faults and restarts; docs/RELIABILITY.md): the
# illustrative IPAST mission with 3 sensors; sensor 1 is killed at tick 150 (t = 7.5 s) and
# dropped from the barrier, its basis reassigned; the actor is killed at the same tick, before it
# has noticed, restarted from its checkpoint and resumes. `ipas run configs/ipast_faults.yaml`
# (distributed) and `--engine inproc` give the same record; the variance timeline marks the
# faults.
name: ipast_faults
kind: ipast
seed: 1                  # measurement, process-noise and sensor-noise streams
grid: {n_r: 20}
field:
  offset: 1.0
  n_p: 9
  width: released
truth:
  kind: random           # Theta(0) ~ U(0, 10); then Theta_{k+1} = A Theta_k + w_k
  bounds: [0.0, 10.0]
  seed: 11
sensors:
  n_s: 3
  noise_std: 0.1
  initial: spread        # N_S sensors at the grid points nearest evenly spread basis centres
start: [0, 0]
goal: [19, 19]
estimation: {lambda_0: 1000.0}
dynamics:
  alpha: 0.001           # (5.13) diffusivity (released code)
  q: 0.01                # Q^c = q I (released code)
  projection: centres    # centres (released code) | grid (least squares over the grid)
time:
  t_final: 40.0          # mission window [0, t_f], s
  dt_kf: 0.05            # Kalman filter step = one tick
  dt_m: 0.1              # measurement period
  dt_c: 0.2              # collection before planning
  dt_p: 1.0              # planning duration
  dt_r: 2.0              # reconfiguration duration
  dt_s: 0.25             # time per grid edge (vehicle speed)
ipast:
  lambda_1: 25.0         # (5.21)
  planner: nowait        # nowait (Sec. 6.4.1) | wait (ch. 3 planner, Sec. 6.4.5)
  alpha_m: 0.0
  alpha_w: 0.0
  update: tmatrix        # tmatrix (5.5)-(5.8) | full (textbook, full measurement row)
  variance: paper
faults:
  report_timeout: 1.0    # s
  actor_restarts: 1
  inject:
    - {sensor: 1, tick: 150, kind: kill}
    - {process: actor, tick: 150, kind: kill}
