# CenterHook: the ring passes through both holes; take it out, turn it over, pass it through both holes again.
# Format: docs/scene-format.md (problem files).
format: tangle-problem
version: 1
name: center_hook
scene: scene.yaml
start: center_hook
goal: center_hook_flipped
robot_start: {state: home}   # a group state of the robot's SRDF
time_limit: 60               # seconds for the whole plan
