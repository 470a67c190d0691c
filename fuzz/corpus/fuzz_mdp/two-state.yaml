states: 2
actions: 2
gamma: 0.9
initial: [1, 0]
rewards:
  - [0, 0.5]
  - [1, 0]
transitions:
  - [0, 0, 0, 1]
  - [0, 1, 1, 1]
  - [1, 0, 0, 0.5]
  - [1, 0, 1, 0.5]
  - [1, 1, 1, 1]
