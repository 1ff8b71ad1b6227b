# CenterHookSlide: CenterHook without the paper's "taken out": from the centre hook to the
# same place turned over, any way; the shortest routes slide the ring over the card's top
# edge (it never leaves the card). Kept for comparison with earlier benchmarks.
# Format: docs/scene-format.md (problem files).
format: tangle-problem
version: 1
name: center_hook_slide
scene: scene.yaml
start: center_hook
goal: center_hook_flipped
robot_start: {state: home}   # a group state of the robot's SRDF
time_limit: 60               # seconds for the whole plan
