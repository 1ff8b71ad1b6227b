# TakeOut: the ring hangs hooked through hole A; take it off the card and lay it on the table.
# Format: docs/scene-format.md (problem files).
format: tangle-problem
version: 1
name: takeout
scene: scene.yaml
start: hooked_a
goal: table_right
robot_start: {state: home}   # a group state of the robot's SRDF
time_limit: 60               # seconds for the whole plan
