# MovePast: the other hanger blocks the rail; take ours off, carry it past, hang it behind.
format: tangle-problem
version: 1
name: move_past
scene: scene.yaml
start: hung_a
goal: hung_c
robot_start: {state: home}
time_limit: 60
