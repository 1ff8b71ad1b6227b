# TurnOver: the key hangs on the ring; make it hang the other way round (off the ring and on again,
# or round it).
format: tangle-problem
version: 1
name: turn_over
scene: scene.yaml
start: hung
goal: hung_flipped
robot_start: {state: home}
time_limit: 60
