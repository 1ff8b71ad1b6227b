# LiftOff: lift the hook off the rail under the shelf and lay the hanger flat on the table.
format: tangle-problem
version: 1
name: lift_off
scene: scene.yaml
start: hung_a
goal: on_table
robot_start: {state: home}
time_limit: 60
