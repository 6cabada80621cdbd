name: ch3-leader-follower
timing:
  control_period: 0.05
  duration: 1000.0
  mode: lockstep
models:
  sentry_diving:
    A: [[-0.51, 0.56, 0, 0.001], [0.22, -0.35, 0, -0.01], [1, 0, 0, 1], [0, 1, 0, 0]]
    B: [[0.143, 0.118], [-0.126, 0.156], [0, 0], [0, 0]]
    C: [[0, 0, 1, 0]]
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
fdi:
  mode: estimator
