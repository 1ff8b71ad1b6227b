# A wire coat hanger on a closet rail (the paper's Fig. 1: "a coat hanger"), written by
# scripts/make_coat_hanger.py: the sizes and their reasons are there; edit it, not this file.
# Units: metres and radians. Quaternions are [w, x, y, z]. Format: docs/scene-format.md.
format: tangle-scene
version: 1
name: coat_hanger

robot: pr2_dual_arm

reference_frame: rail    # the roadmap lives in the rail's frame
roadmap: roadmap.json    # built with: tangle roadmap build scene.yaml (problems/coat_hanger/README.md)

obstacles:
  - name: rail
    fixture: true
    shape: {type: cylinder, radius: 0.0125, length: 0.420}
    # the cylinder's axis (its z) along the world's x: away from the robot
    pose: {position: [0.61000, 0.00000, 1.20000], orientation: [0.70711, 0.00000, 0.70711, 0.00000]}

  - name: shelf
    fixture: true            # above the rail: the hook cannot be lifted far
    shape: {type: box, size: [0.440, 0.30, 0.02]}
    pose: {position: [0.610, 0.0, 1.2650]}

  - name: bracket
    fixture: true            # holds the rail's near end from the shelf
    shape: {type: box, size: [0.01, 0.03, 0.0725]}
    pose: {position: [0.395, 0.0, 1.2188]}

  - name: wall
    fixture: true            # the rail's far end is in it
    shape: {type: box, size: [0.02, 0.80, 0.60]}
    pose: {position: [0.830, 0.0, 1.05]}

  - name: other_hanger
    fixture: true            # hangs on the rail beside ours
    shape: {type: mesh, file: hanger.obj}
    pose: {position: [0.58000, 0.00000, 1.19680], orientation: [0.70711, 0.00000, 0.00000, 0.70711]}

  - name: table
    shape: {type: box, size: [0.45, 1.00, 0.04]}
    pose: {position: [0.57500, 0.00000, 0.70000]}   # top surface at z = 0.72

object:
  name: hanger
  grasps: hanger_grasps.yaml   # generated: tangle grasps generate scene.yaml
  shape: {type: mesh, file: hanger.obj}   # frame: the hook's centre, the hanger in its x-z plane, z up

# Named hanger poses. Without `frame` they are in the rail's frame. Hung: the hook's inside
# 0.3 mm above the rail's top, the hanger facing the robot, its tip to the robot's left
# (turned: to its right); a: 8 cm from the bracket, c: behind the other hanger.
poses:
  hung_a:        {position: [0.00320, 0.00000, -0.13000], orientation: [0.50000, -0.50000, -0.50000, 0.50000]}
  hung_a_turned: {position: [0.00320, 0.00000, -0.13000], orientation: [0.50000, 0.50000, -0.50000, -0.50000]}
  hung_c:        {position: [0.00320, 0.00000, 0.07000], orientation: [0.50000, -0.50000, -0.50000, 0.50000]}
  hung_c_turned: {position: [0.00320, 0.00000, 0.07000], orientation: [0.50000, 0.50000, -0.50000, -0.50000]}
  on_table:      {frame: table, position: [-0.25500, -0.25000, 0.02180], orientation: [0.50000, -0.50000, -0.50000, 0.50000]}
