# Chapter-3 leader-follower team with both diving planes limited to +-0.5 rad (as
# scenarios/ch3_limited_planes.yaml) starting from nearby states (depths within 1 m, level), with two
# faults reported by the oracle at once (issue 14 item 4, docs/design/team_certificate.md §7):
#   * t = 2 s, vehicle 4's stern plane loses half its effect. Its re-design is team-certified, but the
#     team's transient query predicts 25.1 x u_max on vehicle 4's stern plane and, for every factor
#     from 0.64 down, 18.7 x u_max on vehicle 3's bow plane (vehicle 3's own command now: the errors are
#     still large): refused, healthy gain kept, the reason in summary.json.
#   * t = 6 s, vehicle 3's stern plane loses 70 %. The certified re-design predicts 3.62 x u_max at the
#     switch; the same gain x 0.25 (team-certified, margin -0.061) predicts 0.91 x u_max over 60 s and a
#     tail bound 0.56 beyond: committed, every predicted command within the limits.
# fdi.mode oracle: the estimator FDI takes a plane held at its limit for a stuck plane.
name: ch3-limited-planes-fault
timing:
  control_period: 0.05
  duration: 100.0
  mode: lockstep
models:
  sentry_diving:
    A: [[-0.51, 0.56, 0, 0.001], [0.22, -0.35, 0, -0.01], [1, 0, 0, 1], [0, 1, 0, 0]]
    B: [[0.143, 0.118], [-0.126, 0.156], [0, 0], [0, 0]]
    C: [[0, 0, 1, 0]]
    u_max: [0.5, 0.5]
vehicles:
  - {id: 0, role: leader, model: sentry_diving, x0: [0, 0, 500, 0]}
  - {id: 1, model: sentry_diving, x0: [0, 0, 500.5, 0]}
  - {id: 2, model: sentry_diving, x0: [0, 0, 499.5, 0]}
  - {id: 3, model: sentry_diving, x0: [0, 0, 501, 0]}
  - {id: 4, model: sentry_diving, x0: [0, 0, 499, 0]}
  - {id: 5, model: sentry_diving, x0: [0, 0, 500.2, 0]}
  - {id: 6, model: sentry_diving, x0: [0, 0, 499.8, 0]}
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
  - {t: 2, vehicle: 4, actuator: 2, type: loe, effectiveness: 0.5}
  - {t: 6, vehicle: 3, actuator: 2, type: loe, effectiveness: 0.3}
fdi:
  mode: oracle
  delay: 0
