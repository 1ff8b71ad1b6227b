# PutOn: the key lies on the table; thread its hole onto the ring through the gap and let it hang.
format: tangle-problem
version: 1
name: put_on
scene: scene.yaml
start: table_left
goal: hung
robot_start: {state: home}
time_limit: 60
