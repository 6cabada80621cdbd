# Chapter-3 leader-follower team (scenarios/ch3_leader_follower.yaml) with both diving planes of every
# vehicle limited to +-0.5 rad (issue 14 item 4): the plant saturates each plane at its limit and
# summary.json reports the seconds each actuator spent there (saturation_seconds). The healthy design
# ignores the limits: from these initial states (50 m apart, pitch up to 5 rad) the planes sit at their
# limits for the whole mission and the team never reaches consensus. So the re-design for vehicle 3's
# stern plane losing 70 % at t = 200 s is refused: the team's transient query predicts a command of
# about 3800 u_max for the certified gain and 950 u_max at the smallest factor tried
# (docs/design/team_certificate.md §7; summary.json reconfigurations[].team_certificate.reason).
# scenarios/ch3_limited_planes_fault.yaml: the same team from nearby states, where the limits fit.
# fdi.mode is oracle here (the team has no fault): the estimator FDI does not know the limits and
# takes a plane held at its limit for a stuck plane (with mode estimator, vehicles 2, 3, 4 and 6
# classify both planes as lost within seconds, and their agents stop: "AnalyseFaults: every actuator
# is lost").
# Thesis section 3.3.1: seven Sentry AUVs (diving plane), a leader and six
# followers, healthy team (scenario A of Table 3.1).
#
# Model: the linearised Sentry diving dynamics of section 3.3.1 with
# a(2,2) = -0.35; the PDF text lost the sign (chapters 5 and 6 print -0.43 and
# -0.355 for the same entry; +0.35 makes the vehicle open-loop unstable).
# x = [w heave (m/s), q pitch rate (rad/s), z depth (m), theta pitch (rad)],
# u = [bow plane, stern plane] (rad).
#
# Topology: Figure 3.1 is not in the text; this is the graph of
# docs/design/ch3.md §9: follower edges 1-3, 1-4, 1-6, 2-3, 2-6, 3-4,
# 3-5, and the leader pinned to followers 3 and 6 (undirected, connected, a
# spanning tree rooted at the leader; eig(L22) = 0.274 ... 6.014).
#
# Weights: the thesis gives no Q, R. Q = 100 I, R = I (docs/design/ch3.md, FLAW-1): with
# Q = R = I the max-trace design of Theorem 3.1 is stable but slow (max Re eig
# -0.0044, a 230 s time constant) and the local reconfiguration of an outage
# leaves the team slightly unstable; Q = 100 I gives a healthy loop that has
# settled within the mission and certified, team-stable reconfigurations.
# Leader reference: the depth trapezoid of Figures 3.2-3.4.
name: ch3-limited-planes
timing:
  control_period: 0.05
  duration: 1000.0
  mode: lockstep
models:
  sentry_diving:
    A: [[-0.51, 0.56, 0, 0.001], [0.22, -0.35, 0, -0.01], [1, 0, 0, 1], [0, 1, 0, 0]]
    B: [[0.143, 0.118], [-0.126, 0.156], [0, 0], [0, 0]]
    C: [[0, 0, 1, 0]]
    u_max: [0.5, 0.5]
vehicles:
  - {id: 0, role: leader, model: sentry_diving, x0: [3, 0, 500, 2]}
  - {id: 1, model: sentry_diving, x0: [2, 0, 450, -1]}
  - {id: 2, model: sentry_diving, x0: [1, 0, 480, -3]}
  - {id: 3, model: sentry_diving, x0: [3, 0, 550, 1]}
  - {id: 4, model: sentry_diving, x0: [4, 0, 600, 4]}
  - {id: 5, model: sentry_diving, x0: [2, 0, 510, -1]}
  - {id: 6, model: sentry_diving, x0: [2.5, 0, 500, -5]}
leader:
  reference:
    points: [[0, 500], [100, 500], [300, 550], [600, 550], [800, 500], [1000, 500]]
topology:
  directed: false
  edges: [[0, 3], [0, 6], [1, 3], [1, 4], [1, 6], [2, 3], [2, 6], [3, 4], [3, 5]]
design:
  method: ch3_cost
  Q: 100
  R: identity
faults:
  - {t: 200, vehicle: 3, actuator: 2, type: loe, effectiveness: 0.3}
fdi:
  mode: oracle
  delay: 0
