? [a]
: 1
states: 1
