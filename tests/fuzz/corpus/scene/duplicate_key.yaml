start_x: 0
start_x: 0.5
