obstacles:
  - circle: {center: [5, 4], radius: 0.5}
    floor: f1
  - box: {min: [-1, -1], max: [11, 0.5]}
    floor: f0
