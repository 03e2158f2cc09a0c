obstacles: []
