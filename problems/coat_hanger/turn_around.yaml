# TurnAround: take the hook off, turn the hanger round the vertical, hang it on the same place.
format: tangle-problem
version: 1
name: turn_around
scene: scene.yaml
start: hung_a
goal: hung_a_turned
robot_start: {state: home}
time_limit: 60
