# Thesis chapter 4, section 4.3, scenario 1: the faults of scenario 2 (t = 25 s: follower 1 loses
# its fore-starboard thruster; follower 2's fore-port thruster drops to 70 % and its fore-starboard
# one sticks at 1) with NO reconfiguration: the healthy law keeps acting through the faulty
# thrusters. With c3* = 1e6 the faulty loops A + c1 B^f K are unstable (max Re +0.045 for
# follower 1, +0.111 for follower 2): the thesis' "states grow exponentially".
# Choices where the thesis gives nothing (docs/design/ch4.md §7):
#
# Model: the speed-heading subsystem of the Sentry AUV at 1 m/s, x = [surge u, sway v, yaw rate r,
# yaw psi], u = [fore port, fore starboard, aft port, aft starboard] thrusters (columns 1 = 3 and
# 2 = 4 of B: the common mode drives surge, the differential mode heading); y = surge; Bw carries
# the ocean current (the thesis prints it as a row).
#
# Graph (Fig. 4.3 is not in the text), [from, to] = 'to' receives from 'from':
#   N_1 = {0}, N_2 = {0, 1}, N_3 = {1, 4}, N_4 = {2, 3}, N_5 = {4}; pinned 1, 2 (d0* = 2).
# Reference (Fig. 4.4 is not numeric): surge 0 -> 1 m/s in 10 s, 1.5 m/s from 50 to 70 s, back to 1.
# Initial states: leader at rest; follower i at surge 0.1 (i - 3), yaw 0.05 (i - 3).
# Current: independent random walks, intensity 0.02^2 = 4e-4 per s, seed 1.
# Control period 0.01 s: the boundary layer of the sign term needs h below about 0.015 s.
name: ch4-s1-no-reconfiguration
timing:
  control_period: 0.01
  duration: 100.0
  mode: lockstep
models:
  sentry_speed_heading:
    A: [[-0.0401, 0, 0, 0], [0, -0.709, -0.648, 0], [0, -1.770, 1.414, 0], [0, 0, 1.00, 0]]
    B: [[0.44e-3, 0.44e-3, 0.44e-3, 0.44e-3], [0.06e-3, -0.06e-3, 0.06e-3, -0.06e-3],
        [0.49e-3, -0.49e-3, 0.49e-3, -0.49e-3], [0, 0, 0, 0]]
    C: [[1, 0, 0, 0]]
    Bw: [[0.023], [0.017], [0.03], [0]]
vehicles:
  - {id: 0, role: leader, model: sentry_speed_heading, x0: [0, 0, 0, 0]}
  - {id: 1, model: sentry_speed_heading, x0: [-0.2, 0, 0, -0.1]}
  - {id: 2, model: sentry_speed_heading, x0: [-0.1, 0, 0, -0.05]}
  - {id: 3, model: sentry_speed_heading, x0: [0, 0, 0, 0]}
  - {id: 4, model: sentry_speed_heading, x0: [0.1, 0, 0, 0.05]}
  - {id: 5, model: sentry_speed_heading, x0: [0.2, 0, 0, 0.1]}
leader:
  reference:
    points: [[0, 0], [10, 1.0], [40, 1.0], [50, 1.5], [70, 1.5], [80, 1.0], [100, 1.0]]
topology:
  directed: true
  edges: [[0, 1], [0, 2], [1, 2], [1, 3], [4, 3], [2, 4], [3, 4], [4, 5]]
design:
  method: ch4_hinf
  ch4:
    coupling: closed_form
    c3: 1.0e6
    epsilon_Q: 0.05
    gamma_factor: 1.5
    u0_margin: 1.2
    delta0: 0.05
    layer_epsilon: 0.01
    reconfigure: false
    lmi: {regularise: true, sigma_u: 1000, gain_bound: 1, x_lower: 0.1}
    envelope: [3.0, 1.0, 1.0, 3.14]
faults:
  - {t: 25, vehicle: 1, actuator: 2, type: outage}
  - {t: 25, vehicle: 2, actuator: 1, type: loe, effectiveness: 0.7}
  - {t: 25, vehicle: 2, actuator: 2, type: stuck, value: 1.0}
fdi:
  mode: oracle
  delay: 5.0
disturbance: {current_intensity: 4.0e-4, seed: 1}
