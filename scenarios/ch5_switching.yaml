# Thesis chapter 5, section 5.3 (scenario A, healthy team): a leader and six
# Sentry AUVs (diving plane at 1.5 m/s) on a directed communication graph that
# switches G1 -> G3 -> G2 -> G3 -> G1 ... every 100 s (dwell time 100 s).
# Choices of docs/design/ch5.md §5.3 where the thesis gives nothing:
#
# Model (docs/design/ch5.md §5.1): x = [w heave speed, q pitch rate, z depth, theta pitch],
# u = [bow plane, stern plane]; Bw carries the ocean current into heave and pitch.
#
# Graphs (Figure 5.1 is not in the text; docs/design/ch5.md §5.3), [from, to] = 'to' receives
# from 'from'; each has a directed spanning tree rooted at the leader and cycles:
#   G1: pinned 1, 4;  G2: pinned 2;  G3: pinned 1, 6.   lambda_M = 9.607.
#
# Initial states: leader at rest at depth 0; followers z = 8, -6, 12, -10, 4, -3 m,
# theta = 0.05, -0.05, 0, 0.02, -0.02, 0 rad.
#
# Leader reference: depth 0 -> 20 m at t = 0, 20 -> 50 m at 250 s, 50 -> 35 m at
# 600 s, each a 60-s cosine ramp z0 + (z1 - z0)(1 - cos(pi s / 60)) / 2,
# approximated here by piecewise-linear points every 5 s.
#
# Disturbance: independent random walks per vehicle, w_{k+1} = w_k + 0.02 sqrt(h) N(0, 1)
# (intensity 0.02^2 = 4e-4 per s), seed 12345: the same realisation in every run.
#
# Design (docs/design/ch5.md §2): Q = I_4, F = [0 0 1 0] (integral of the depth error, p = 1),
# Q2 = I_1, epsilon1 = epsilon2 = 0.01; K_2 by the convex-hull Lyapunov function
# with M = 2 (Algorithm 5.1; k2: quad selects Lemma 5.3).
name: ch5-switching
timing:
  control_period: 0.05
  duration: 1000.0
  mode: lockstep
models:
  sentry_diving_ch5:
    A: [[-0.61, 0.68, 0, 0.001], [0.27, -0.43, 0, -0.01], [1.00, 0, 0, 1.00], [0, 1.00, 0, 0]]
    B: [[0.205, 0.17], [-0.18, 0.22], [0, 0], [0, 0]]
    C: [[0, 0, 1, 0]]
    Bw: [[0.0402], [0.0311], [0], [0]]
vehicles:
  - {id: 0, role: leader, model: sentry_diving_ch5, x0: [0, 0, 0, 0]}
  - {id: 1, model: sentry_diving_ch5, x0: [0, 0, 8, 0.05]}
  - {id: 2, model: sentry_diving_ch5, x0: [0, 0, -6, -0.05]}
  - {id: 3, model: sentry_diving_ch5, x0: [0, 0, 12, 0]}
  - {id: 4, model: sentry_diving_ch5, x0: [0, 0, -10, 0.02]}
  - {id: 5, model: sentry_diving_ch5, x0: [0, 0, 4, -0.02]}
  - {id: 6, model: sentry_diving_ch5, x0: [0, 0, -3, 0]}
leader:
  reference:
    points: [[0, 0], [5, 0.3407], [10, 1.3397], [15, 2.9289], [20, 5], [25, 7.4118], [30, 10], [35, 12.5882],
             [40, 15], [45, 17.0711], [50, 18.6603], [55, 19.6593], [60, 20],
             [250, 20], [255, 20.5111], [260, 22.0096], [265, 24.3934], [270, 27.5], [275, 31.1177], [280, 35],
             [285, 38.8823], [290, 42.5], [295, 45.6066], [300, 47.9904], [305, 49.4889], [310, 50],
             [600, 50], [605, 49.7444], [610, 48.9952], [615, 47.8033], [620, 46.25], [625, 44.4411], [630, 42.5],
             [635, 40.5589], [640, 38.75], [645, 37.1967], [650, 36.0048], [655, 35.2556], [660, 35], [1000, 35]]
topology:
  directed: true
  graphs:
    G1: {edges: [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 6], [6, 1], [0, 4]]}
    G2: {edges: [[0, 2], [2, 1], [1, 3], [2, 3], [3, 5], [5, 4], [4, 6], [6, 5]]}
    G3: {edges: [[0, 1], [0, 6], [1, 2], [2, 1], [6, 5], [5, 4], [4, 3], [3, 2]]}
  schedule: [[0, G1], [100, G3], [200, G2], [300, G3]]
  period: 400
design:
  method: ch5_switched
  Q: identity
  R: identity
  ch5: {k2: hull, M: 2, F: [[0, 0, 1, 0]], epsilon1: 0.01, epsilon2: 0.01, Q2: identity}
disturbance: {current_intensity: 4.0e-4, seed: 12345}
fdi:
  mode: oracle
