# TakeOff: the key hangs on the ring; slide it round to the gap, through it, and lay it on the table.
format: tangle-problem
version: 1
name: take_off
scene: scene.yaml
start: hung
goal: table_right
robot_start: {state: home}
time_limit: 60
