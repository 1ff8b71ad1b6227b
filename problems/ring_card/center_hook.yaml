# CenterHook: the ring passes through both holes; take it out, turn it over, pass it through
# both holes again. The paper: the ring "must be taken out, flipped, and reinserted", so the
# path passes `off_card` (8 cm in front of the card): without it, half the seeds' shortest
# routes slide the ring over the card's top edge and never take it out (center_hook_slide).
# Format: docs/scene-format.md (problem files).
format: tangle-problem
version: 1
name: center_hook
scene: scene.yaml
start: center_hook
via: [off_card]              # the object path passes these poses, in order
goal: center_hook_flipped
robot_start: {state: home}   # a group state of the robot's SRDF
time_limit: 60               # seconds for the whole plan
