radars:
  - id: "R 1"
    position: {x_m: .nan, y_m: 1e400}
    sigma_range_m: -1
estimation: {scheme: 9, estimator: foo, blok_period_s: 3}
