radars:
  - {id: R1, position: {x_m: 0, y_m: 0}}
  - {id: R2, position: {x_m: 1e5, y_m: 0}}
