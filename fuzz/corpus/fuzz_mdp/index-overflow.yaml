states: 2
actions: 1
gamma: 0.5
rewards: [[0], [1]]
transitions: [[1e10, 0, 0, 1]]
