states: 2
actions: 1
gamma: 0.5
rewards: [[0], [1]]
transitions_csv: t.csv
#--csv
state,action,next_state,probability
0,0,1,1
1,0,0,0.25
1,0,1,0.75
