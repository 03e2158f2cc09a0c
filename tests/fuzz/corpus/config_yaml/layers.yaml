walls: [A-WALL*]
doors: [A-DOOR]
stairs: []
door_blocks: ["*DOOR*"]
