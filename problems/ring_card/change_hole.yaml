# ChangeHole: move the ring from hole A to hole B.
# Format: docs/scene-format.md (problem files).
format: tangle-problem
version: 1
name: change_hole
scene: scene.yaml
start: hooked_a
goal: hooked_b
robot_start: {state: home}   # a group state of the robot's SRDF
time_limit: 60               # seconds for the whole plan
