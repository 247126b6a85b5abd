radar: &r {sigma_range_m: 30, sigma_azimuth_deg: 0.05}
radars:
  - <<: *r
    id: R1
    position: {x_m: 0, y_m: 0}
