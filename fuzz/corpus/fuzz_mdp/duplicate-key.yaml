states: 1
actions: 1
gamma: 0.5
rewards: [[1]]
states: 2
transitions: [[0, 0, 0, 1]]
