# A chapter-4 team the thesis and issue 10 do not name, for the independent check
# (tests/integration/test_ch4_independent_check.py, docs/design/ch4.md §12): the method of
# scenarios 1-3 on another graph with another pinning, other faults, another current and another
# reference. The test compares the run with a reference implementation written from the design
# note in Python (tests/integration/ch4_reference.py), not from the C++ code.
#
# Model: the Sentry speed-heading subsystem of scenarios 1-3 (columns 1 = 3 and 2 = 4 of B).
# Graph, [from, to] = 'to' receives from 'from': the leader pins follower 3 only (d0* = 1);
#   N_1 = {3, 4}, N_2 = {1}, N_3 = {0}, N_4 = {2}: a directed cycle 1 -> 2 -> 4 -> 1 fed by 3.
# Faults: follower 1's aft-port thruster sticks at 2.0 at 12 s; follower 4 loses its
#   fore-starboard thruster and its aft-port one drops to 60 % at 12 s (outage plus LOE);
#   the oracle reports both 3 s later.
# Reference: surge 0 -> 0.8 m/s over 8 s, 1.2 m/s from 18 to 22 s, back to 0.8 m/s by 26 s.
# Current: random walks of intensity 4e-4 per s, seed 7, on every vehicle and the leader.
name: ch4-independent-check
timing:
  control_period: 0.01
  duration: 30.0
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
  - {id: 1, model: sentry_speed_heading, x0: [0.15, 0, 0, 0.08]}
  - {id: 2, model: sentry_speed_heading, x0: [-0.1, 0, 0, -0.04]}
  - {id: 3, model: sentry_speed_heading, x0: [0.05, 0, 0, 0.02]}
  - {id: 4, model: sentry_speed_heading, x0: [-0.2, 0, 0, -0.1]}
leader:
  reference:
    points: [[0, 0], [8, 0.8], [16, 0.8], [18, 1.2], [22, 1.2], [26, 0.8], [30, 0.8]]
topology:
  directed: true
  edges: [[0, 3], [3, 1], [4, 1], [1, 2], [2, 4]]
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
    reconfigure: true
    lmi: {regularise: true, sigma_u: 1000, gain_bound: 1, x_lower: 0.1}
faults:
  - {t: 12, vehicle: 1, actuator: 3, type: stuck, value: 2.0}
  - {t: 12, vehicle: 4, actuator: 2, type: outage}
  - {t: 12, vehicle: 4, actuator: 3, type: loe, effectiveness: 0.6}
fdi:
  mode: oracle
  delay: 3.0
disturbance: {current_intensity: 4.0e-4, seed: 7}
