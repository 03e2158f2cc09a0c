# Two floors joined by the stairwell at x 0-4 m, y 7-12 m (formats/floors.md).
floors:
  - id: ground
    name: Ground floor
    elevation: 0.0
    ceiling: 3.0
    flight_height: 1.5
    offset: [0.0, 0.0, 0.0]
    regions:
      - {at: [2.0, 9.5], kind: stairwell, name: Stairs}
  - id: first
    name: First floor
    elevation: 3.5
    ceiling: 3.0
    flight_height: 1.5
    offset: [0.0, 0.0, 0.0]
    regions:
      - {at: [2.0, 9.5], kind: stairwell, name: Stairs}
