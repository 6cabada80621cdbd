# Thesis chapter 6, section 6.3, scenario D: six Sentry AUVs of two model sets (odd and even ids,
# surge speed 1 m/s) regulate their depth to the ramp v = R w of an exo-system that only vehicle 1
# hears; each runs the local internal-model controller (6.3)-(6.4) and designs its own gains
# (docs/design/ch6.md).
#
# Graph: the printed Laplacian L; vehicle i receives y_j and yhat_j from j where L(i, j) = -1
# (directed); the exo node 0 pins vehicle 1 (g_10 = 1).
# Choices where the thesis gives none (docs/design/ch6.md): w(0) = [0, 0.1] (ramp 0.1 m/s from 0),
# depths z_i(0) = 2, -1, 3, -2, 1, -3 m, other states 0; Q_i = 1, R_i = 0.01 I, q_i = 0.01,
# B_c^2 = [0; 1]; P2: eta_1 = 1.01, cost scale s = 1e-4, kappa = 2 max kappa_min over scenarios A-D
# (0.1156). Control period 20 ms: scenario C's reconfigured loop diverges sampled at 50 ms.
# Scenario D (t_f = 50 s): outage of vehicle 1 actuator 1 and vehicle 6 actuator 2; vehicle 4 LOE 50 %
# on both channels (Gamma = 0.5 I).
# Table 6.1 delay: the oracle FDI reports every fault 20 s after it (reconfiguration at t_f + Delta).
name: ch6-D-d20
timing:
  control_period: 0.02
  duration: 300.0
  mode: lockstep
models:
  sentry_odd:
    A: [[-0.509, 0.566, 0, 0.001], [0.225, -0.355, 0, -0.0105], [1.00, 0, 0, 1.00], [0, 1.00, 0, 0]]
    B: [[0.146, 0.120], [-0.128, 0.160], [0, 0], [0, 0]]
    C: [[0, 0, 1, 0]]
  sentry_even:
    A: [[-0.464, 0.442, 0, 0.0012], [0.213, -0.337, 0, -0.0134], [1.00, 0, 0, 1.00], [0, 1.00, 0, 0]]
    B: [[0.134, 0.110], [-0.117, 0.1460], [0, 0], [0, 0]]
    C: [[0, 0, 1, 0]]
vehicles:
  - {id: 1, model: sentry_odd, x0: [0, 0, 2, 0]}
  - {id: 2, model: sentry_even, x0: [0, 0, -1, 0]}
  - {id: 3, model: sentry_odd, x0: [0, 0, 3, 0]}
  - {id: 4, model: sentry_even, x0: [0, 0, -2, 0]}
  - {id: 5, model: sentry_odd, x0: [0, 0, 1, 0]}
  - {id: 6, model: sentry_even, x0: [0, 0, -3, 0]}
exo:
  id: 0
  S: [[0, 1], [0, 0]]
  R: [[1, 0]]
  w0: [0, 0.1]
topology:
  directed: true
  edges: [[0, 1], [5, 1], [1, 2], [4, 2], [2, 3], [4, 3], [2, 4], [5, 4], [4, 5], [6, 5], [1, 6], [3, 6], [5, 6]]
design:
  method: ch6_output_regulation
  Q: 1
  R: 0.01
  ch6: {q: 0.01, eta1: 1.01, cost_scale: 1.0e-4, kappa: 0.1156, Bc2: [[0], [1]], observer_lmi: corrected}
faults:
  - {t: 50, vehicle: 1, actuator: 1, type: outage}
  - {t: 50, vehicle: 6, actuator: 2, type: outage}
  - {t: 50, vehicle: 4, actuator: 1, type: loe, effectiveness: 0.5}
  - {t: 50, vehicle: 4, actuator: 2, type: loe, effectiveness: 0.5}
fdi:
  mode: oracle
  delay: 20
