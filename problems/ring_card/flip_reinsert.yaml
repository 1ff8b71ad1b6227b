# FlipReinsert: take the ring off hole A, turn it over, hook it on hole A again.
# Format: docs/scene-format.md (problem files).
format: tangle-problem
version: 1
name: flip_reinsert
scene: scene.yaml
start: hooked_a
goal: hooked_a_flipped
robot_start: {state: home}   # a group state of the robot's SRDF
time_limit: 60               # seconds for the whole plan
