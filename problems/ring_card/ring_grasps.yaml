# The ring's grasps (the paper's Fig. 6), written by scripts/make_ring_grasps.py.
# Each grasp: the gripper tool frame's pose in the ring's frame (position, orientation w x y z);
# tool x is the approach direction, tool y the fingers' closing direction.
format: tangle-grasps
version: 1
object: ring
pre_grasp_distance: 0.08   # the approach starts this far back along tool x [m]
finger_open: 0.015         # finger joint when open: a 30 mm opening for the 5 mm wire, narrow enough for two hands at one ring [m]
finger_closed: 0.002       # finger joint when closed on the 5 mm wire: 0.5 mm of squeeze [m]
# Openings tried for an approach or a release, widest first: fully open; a third of the way
# down; just clear of the wire (4 mm past closed), for when the card leaves no more room.
finger_openings: [0.015, 0.006333333333333333, 0.006]
# Aligned grasps: the tool point 0.75 mm nearer the ring's centre and their own finger_closed, for the
# wire curves along the straight pads (scripts/make_ring_grasps.py says how).
grasps:
  - {name: sideways_030_regular, position: [0.030310889, 0.017500000, 0.000000000], orientation: [0.183012702, 0.183012702, -0.683012702, -0.683012702]}
  - {name: sideways_030_flipped, position: [0.030310889, 0.017500000, 0.000000000], orientation: [0.183012702, -0.183012702, 0.683012702, -0.683012702]}
  - {name: aligned_030_regular, position: [0.029661370, 0.017125000, 0.000000000], orientation: [0.612372436, 0.353553391, 0.612372436, -0.353553391], finger_closed: 0.00275}
  - {name: aligned_030_flipped, position: [0.029661370, 0.017125000, 0.000000000], orientation: [0.353553391, -0.612372436, 0.353553391, 0.612372436], finger_closed: 0.00275}
  - {name: sideways_090_regular, position: [0.000000000, 0.035000000, 0.000000000], orientation: [0.500000000, 0.500000000, -0.500000000, -0.500000000]}
  - {name: sideways_090_flipped, position: [0.000000000, 0.035000000, 0.000000000], orientation: [0.500000000, -0.500000000, 0.500000000, -0.500000000]}
  - {name: aligned_090_regular, position: [0.000000000, 0.034250000, 0.000000000], orientation: [0.707106781, 0.000000000, 0.707106781, -0.000000000], finger_closed: 0.00275}
  - {name: aligned_090_flipped, position: [0.000000000, 0.034250000, 0.000000000], orientation: [0.000000000, -0.707106781, 0.000000000, 0.707106781], finger_closed: 0.00275}
  - {name: sideways_150_regular, position: [-0.030310889, 0.017500000, 0.000000000], orientation: [0.683012702, 0.683012702, -0.183012702, -0.183012702]}
  - {name: sideways_150_flipped, position: [-0.030310889, 0.017500000, 0.000000000], orientation: [0.683012702, -0.683012702, 0.183012702, -0.183012702]}
  - {name: aligned_150_regular, position: [-0.029661370, 0.017125000, 0.000000000], orientation: [0.612372436, -0.353553391, 0.612372436, 0.353553391], finger_closed: 0.00275}
  - {name: aligned_150_flipped, position: [-0.029661370, 0.017125000, 0.000000000], orientation: [0.353553391, 0.612372436, 0.353553391, -0.612372436], finger_closed: 0.00275}
  - {name: sideways_210_regular, position: [-0.030310889, -0.017500000, 0.000000000], orientation: [0.683012702, 0.683012702, 0.183012702, 0.183012702]}
  - {name: sideways_210_flipped, position: [-0.030310889, -0.017500000, 0.000000000], orientation: [0.683012702, -0.683012702, -0.183012702, 0.183012702]}
  - {name: aligned_210_regular, position: [-0.029661370, -0.017125000, 0.000000000], orientation: [0.353553391, -0.612372436, 0.353553391, 0.612372436], finger_closed: 0.00275}
  - {name: aligned_210_flipped, position: [-0.029661370, -0.017125000, 0.000000000], orientation: [0.612372436, 0.353553391, 0.612372436, -0.353553391], finger_closed: 0.00275}
  - {name: sideways_270_regular, position: [-0.000000000, -0.035000000, 0.000000000], orientation: [0.500000000, 0.500000000, 0.500000000, 0.500000000]}
  - {name: sideways_270_flipped, position: [-0.000000000, -0.035000000, 0.000000000], orientation: [0.500000000, -0.500000000, -0.500000000, 0.500000000]}
  - {name: aligned_270_regular, position: [-0.000000000, -0.034250000, 0.000000000], orientation: [0.000000000, -0.707106781, 0.000000000, 0.707106781], finger_closed: 0.00275}
  - {name: aligned_270_flipped, position: [-0.000000000, -0.034250000, 0.000000000], orientation: [0.707106781, 0.000000000, 0.707106781, -0.000000000], finger_closed: 0.00275}
  - {name: sideways_330_regular, position: [0.030310889, -0.017500000, 0.000000000], orientation: [0.183012702, 0.183012702, 0.683012702, 0.683012702]}
  - {name: sideways_330_flipped, position: [0.030310889, -0.017500000, 0.000000000], orientation: [0.183012702, -0.183012702, -0.683012702, 0.683012702]}
  - {name: aligned_330_regular, position: [0.029661370, -0.017125000, 0.000000000], orientation: [0.353553391, 0.612372436, 0.353553391, -0.612372436], finger_closed: 0.00275}
  - {name: aligned_330_flipped, position: [0.029661370, -0.017125000, 0.000000000], orientation: [0.612372436, -0.353553391, 0.612372436, 0.353553391], finger_closed: 0.00275}
