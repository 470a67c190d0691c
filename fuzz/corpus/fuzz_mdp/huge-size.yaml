states: 100000000
actions: 1000000
gamma: 0.9
rewards: []
transitions: []
