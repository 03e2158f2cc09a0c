sequence: [r1, r4]
