obstacles:
  - box: {min: [2, 2], max: [3, 3]}
    floor: f0
