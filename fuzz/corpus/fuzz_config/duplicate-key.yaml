horizon: 100
horizon: 200
