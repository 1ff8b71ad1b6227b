# Key configurations of the ring-and-card scene: the start/goal pairs a person placed to
# grow the object roadmap (the paper's Algorithm 1). Written by
# scripts/place_key_configurations.py, which says why each pose is where it is.
# Poses are in the card's frame unless they name another; names not defined here are the
# scene's poses.
# Grow: build/tangle roadmap grow problems/ring_card/scene.yaml problems/ring_card/key_configurations.yaml
format: tangle-key-configurations
version: 1
poses:
  a_gap_up: {position: [-0.03500, -0.04370, 0.00000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  a_flipped_gap_up: {position: [-0.03500, -0.04370, 0.00000], orientation: [0.500000, -0.500000, -0.500000, 0.500000]}
  a_slide_1: {position: [-0.03500, -0.05170, 0.00000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  a_flipped_slide_1: {position: [-0.03500, -0.05170, 0.00000], orientation: [0.500000, -0.500000, -0.500000, 0.500000]}
  a_slide_2: {position: [-0.03500, -0.05970, 0.00000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  a_flipped_slide_2: {position: [-0.03500, -0.05970, 0.00000], orientation: [0.500000, -0.500000, -0.500000, 0.500000]}
  a_slide_3: {position: [-0.03500, -0.06770, 0.00000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  a_flipped_slide_3: {position: [-0.03500, -0.06770, 0.00000], orientation: [0.500000, -0.500000, -0.500000, 0.500000]}
  a_slide_4: {position: [-0.03500, -0.07570, 0.00000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  a_flipped_slide_4: {position: [-0.03500, -0.07570, 0.00000], orientation: [0.500000, -0.500000, -0.500000, 0.500000]}
  a_slide_5: {position: [-0.03500, -0.08370, 0.00000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  a_flipped_slide_5: {position: [-0.03500, -0.08370, 0.00000], orientation: [0.500000, -0.500000, -0.500000, 0.500000]}
  a_front: {position: [-0.03500, -0.08370, -0.06000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  a_front_quarter: {position: [-0.03500, -0.08370, -0.06000], orientation: [0.000000, 0.707107, 0.707107, 0.000000]}
  a_front_flipped: {position: [-0.03500, -0.08370, -0.06000], orientation: [0.500000, -0.500000, -0.500000, 0.500000]}
  a_out: {position: [-0.08000, -0.11370, -0.06000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  a_out_quarter: {position: [-0.08000, -0.11370, -0.06000], orientation: [0.000000, 0.707107, 0.707107, 0.000000]}
  a_out_flipped: {position: [-0.08000, -0.11370, -0.06000], orientation: [0.500000, -0.500000, -0.500000, 0.500000]}
  b_gap_up: {position: [0.03500, -0.04370, 0.00000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  b_flipped_gap_up: {position: [0.03500, -0.04370, 0.00000], orientation: [0.500000, -0.500000, -0.500000, 0.500000]}
  b_slide_1: {position: [0.03500, -0.05170, 0.00000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  b_flipped_slide_1: {position: [0.03500, -0.05170, 0.00000], orientation: [0.500000, -0.500000, -0.500000, 0.500000]}
  b_slide_2: {position: [0.03500, -0.05970, 0.00000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  b_flipped_slide_2: {position: [0.03500, -0.05970, 0.00000], orientation: [0.500000, -0.500000, -0.500000, 0.500000]}
  b_slide_3: {position: [0.03500, -0.06770, 0.00000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  b_flipped_slide_3: {position: [0.03500, -0.06770, 0.00000], orientation: [0.500000, -0.500000, -0.500000, 0.500000]}
  b_slide_4: {position: [0.03500, -0.07570, 0.00000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  b_flipped_slide_4: {position: [0.03500, -0.07570, 0.00000], orientation: [0.500000, -0.500000, -0.500000, 0.500000]}
  b_slide_5: {position: [0.03500, -0.08370, 0.00000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  b_flipped_slide_5: {position: [0.03500, -0.08370, 0.00000], orientation: [0.500000, -0.500000, -0.500000, 0.500000]}
  b_front: {position: [0.03500, -0.08370, -0.06000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  b_front_quarter: {position: [0.03500, -0.08370, -0.06000], orientation: [0.000000, 0.707107, 0.707107, 0.000000]}
  b_front_flipped: {position: [0.03500, -0.08370, -0.06000], orientation: [0.500000, -0.500000, -0.500000, 0.500000]}
  b_out: {position: [0.08000, -0.11370, -0.06000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  b_out_quarter: {position: [0.08000, -0.11370, -0.06000], orientation: [0.000000, 0.707107, 0.707107, 0.000000]}
  b_out_flipped: {position: [0.08000, -0.11370, -0.06000], orientation: [0.500000, -0.500000, -0.500000, 0.500000]}
  ch_stand_60: {position: [0.00000, -0.01183, -0.01010], orientation: [0.353553, -0.612372, 0.612372, 0.353553]}
  ch_stand_70: {position: [0.00000, -0.00999, -0.01096], orientation: [0.405580, -0.579228, 0.579228, 0.405580]}
  ch_stand_80: {position: [0.00000, -0.00803, -0.01148], orientation: [0.454519, -0.541675, 0.541675, 0.454519]}
  ch_gap_b: {position: [0.00000, -0.00702, -0.01162], orientation: [0.665869, -0.726668, -0.124623, -0.114196]}
  ch_swing_1: {position: [-0.00007, -0.00356, -0.01162], orientation: [0.670933, -0.719150, -0.162483, -0.079190]}
  ch_swing_2: {position: [-0.00051, -0.00013, -0.01162], orientation: [0.674158, -0.709661, -0.199897, -0.043968]}
  ch_swing_3: {position: [-0.00130, 0.00323, -0.01162], orientation: [0.675535, -0.698227, -0.236764, -0.008625]}
  ch_swing_4: {position: [-0.00244, 0.00649, -0.01162], orientation: [0.675061, -0.684879, -0.272982, 0.026742]}
  ch_swing_5: {position: [-0.00391, 0.00962, -0.01162], orientation: [0.672736, -0.669653, -0.308452, 0.062035]}
  ch_swing_6: {position: [-0.00571, 0.01257, -0.01162], orientation: [0.668567, -0.652592, -0.343076, 0.097158]}
  ch_swing_7: {position: [-0.00780, 0.01533, -0.01162], orientation: [0.662566, -0.633743, -0.376760, 0.132015]}
  ch_swing_8: {position: [-0.01016, 0.01784, -0.01162], orientation: [0.654749, -0.613156, -0.409411, 0.166510]}
  ch_swing_9: {position: [-0.01278, 0.02010, -0.01162], orientation: [0.645137, -0.590889, -0.440940, 0.200549]}
  ch_top_roll: {position: [-0.01278, 0.02010, -0.01162], orientation: [0.642524, -0.227831, -0.701192, -0.208769]}
  ch_top_gap_a: {position: [-0.01278, 0.02010, -0.01162], orientation: [0.404047, 0.218861, -0.704044, -0.541450]}
  ch_lift_1: {position: [-0.01278, 0.02810, -0.01162], orientation: [0.404047, 0.218861, -0.704044, -0.541450]}
  ch_lift_2: {position: [-0.01278, 0.03610, -0.01162], orientation: [0.404047, 0.218861, -0.704044, -0.541450]}
  ch_lift_3: {position: [-0.01278, 0.04410, -0.01162], orientation: [0.404047, 0.218861, -0.704044, -0.541450]}
  ch_lift_4: {position: [-0.01278, 0.05210, -0.01162], orientation: [0.404047, 0.218861, -0.704044, -0.541450]}
  ch_lift_5: {position: [-0.01278, 0.06010, -0.01162], orientation: [0.404047, 0.218861, -0.704044, -0.541450]}
  ch_lift_6: {position: [-0.01278, 0.06810, -0.01162], orientation: [0.404047, 0.218861, -0.704044, -0.541450]}
  ch_lift_7: {position: [-0.01278, 0.07610, -0.01162], orientation: [0.404047, 0.218861, -0.704044, -0.541450]}
  ch_front: {position: [-0.01278, 0.07610, -0.08162], orientation: [0.404047, 0.218861, -0.704044, -0.541450]}
  ch_stand_60_flipped: {position: [-0.00000, -0.01183, 0.01010], orientation: [0.353553, 0.612372, -0.612372, 0.353553]}
  ch_stand_70_flipped: {position: [-0.00000, -0.00999, 0.01096], orientation: [0.405580, 0.579228, -0.579228, 0.405580]}
  ch_stand_80_flipped: {position: [-0.00000, -0.00803, 0.01148], orientation: [0.454519, 0.541675, -0.541675, 0.454519]}
  ch_gap_b_flipped: {position: [-0.00000, -0.00702, 0.01162], orientation: [0.114196, 0.124623, 0.726668, -0.665869]}
  ch_swing_1_flipped: {position: [0.00007, -0.00356, 0.01162], orientation: [0.079190, 0.162483, 0.719150, -0.670933]}
  ch_swing_2_flipped: {position: [0.00051, -0.00013, 0.01162], orientation: [0.043968, 0.199897, 0.709661, -0.674158]}
  ch_swing_3_flipped: {position: [0.00130, 0.00323, 0.01162], orientation: [0.008625, 0.236764, 0.698227, -0.675535]}
  ch_swing_4_flipped: {position: [0.00244, 0.00649, 0.01162], orientation: [0.026742, -0.272982, -0.684879, 0.675061]}
  ch_swing_5_flipped: {position: [0.00391, 0.00962, 0.01162], orientation: [0.062035, -0.308452, -0.669653, 0.672736]}
  ch_swing_6_flipped: {position: [0.00571, 0.01257, 0.01162], orientation: [0.097158, -0.343076, -0.652592, 0.668567]}
  ch_swing_7_flipped: {position: [0.00780, 0.01533, 0.01162], orientation: [0.132015, -0.376760, -0.633743, 0.662566]}
  ch_swing_8_flipped: {position: [0.01016, 0.01784, 0.01162], orientation: [0.166510, -0.409411, -0.613156, 0.654749]}
  ch_swing_9_flipped: {position: [0.01278, 0.02010, 0.01162], orientation: [0.200549, -0.440940, -0.590889, 0.645137]}
  ch_top_roll_flipped: {position: [0.01278, 0.02010, 0.01162], orientation: [0.208769, 0.701192, 0.227831, -0.642524]}
  ch_top_gap_a_flipped: {position: [0.01278, 0.02010, 0.01162], orientation: [0.541450, 0.704044, -0.218861, -0.404047]}
  ch_lift_1_flipped: {position: [0.01278, 0.02810, 0.01162], orientation: [0.541450, 0.704044, -0.218861, -0.404047]}
  ch_lift_2_flipped: {position: [0.01278, 0.03610, 0.01162], orientation: [0.541450, 0.704044, -0.218861, -0.404047]}
  ch_lift_3_flipped: {position: [0.01278, 0.04410, 0.01162], orientation: [0.541450, 0.704044, -0.218861, -0.404047]}
  ch_lift_4_flipped: {position: [0.01278, 0.05210, 0.01162], orientation: [0.541450, 0.704044, -0.218861, -0.404047]}
  ch_lift_5_flipped: {position: [0.01278, 0.06010, 0.01162], orientation: [0.541450, 0.704044, -0.218861, -0.404047]}
  ch_lift_6_flipped: {position: [0.01278, 0.06810, 0.01162], orientation: [0.541450, 0.704044, -0.218861, -0.404047]}
  ch_lift_7_flipped: {position: [0.01278, 0.07610, 0.01162], orientation: [0.541450, 0.704044, -0.218861, -0.404047]}
  ch_front_flipped: {position: [0.01278, 0.07610, 0.08162], orientation: [0.541450, 0.704044, -0.218861, -0.404047]}
  side_a_far: {position: [-0.13000, 0.00000, 0.06000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  side_a_near: {position: [-0.13000, 0.00000, -0.06000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  side_b_far: {position: [0.13000, 0.00000, 0.06000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  side_b_near: {position: [0.13000, 0.00000, -0.06000], orientation: [0.500000, 0.500000, 0.500000, 0.500000]}
  above_table_right: {position: [-0.18000, -0.14700, -0.10000], orientation: [0.500000, -0.500000, -0.500000, -0.500000]}
  above_table_left: {position: [0.22000, -0.14700, -0.10000], orientation: [0.500000, -0.500000, -0.500000, -0.500000]}
  over_table_right: {frame: table, position: [-0.28500, -0.20000, 0.07280], orientation: [0.923880, -0.000000, 0.000000, -0.382683]}
  over_table_left: {frame: table, position: [-0.28500, 0.20000, 0.07280], orientation: [0.923880, 0.000000, 0.000000, 0.382683]}
pairs:
  - [hooked_a, a_gap_up]
  - [a_gap_up, a_slide_1]
  - [a_slide_1, a_slide_2]
  - [a_slide_2, a_slide_3]
  - [a_slide_3, a_slide_4]
  - [a_slide_4, a_slide_5]
  - [a_slide_5, a_front]
  - [a_front, a_front_quarter]
  - [a_front_quarter, a_front_flipped]
  - [a_front_flipped, a_flipped_slide_5]
  - [a_flipped_slide_5, a_flipped_slide_4]
  - [a_flipped_slide_4, a_flipped_slide_3]
  - [a_flipped_slide_3, a_flipped_slide_2]
  - [a_flipped_slide_2, a_flipped_slide_1]
  - [a_flipped_slide_1, a_flipped_gap_up]
  - [a_flipped_gap_up, hooked_a_flipped]
  - [a_front, a_out, keep]
  - [a_out, a_out_quarter, keep]
  - [a_out_quarter, a_out_flipped, keep]
  - [a_out_flipped, a_front_flipped, keep]
  - [hooked_b, b_gap_up]
  - [b_gap_up, b_slide_1]
  - [b_slide_1, b_slide_2]
  - [b_slide_2, b_slide_3]
  - [b_slide_3, b_slide_4]
  - [b_slide_4, b_slide_5]
  - [b_slide_5, b_front]
  - [b_front, b_front_quarter]
  - [b_front_quarter, b_front_flipped]
  - [b_front_flipped, b_flipped_slide_5]
  - [b_flipped_slide_5, b_flipped_slide_4]
  - [b_flipped_slide_4, b_flipped_slide_3]
  - [b_flipped_slide_3, b_flipped_slide_2]
  - [b_flipped_slide_2, b_flipped_slide_1]
  - [b_flipped_slide_1, b_flipped_gap_up]
  - [b_flipped_gap_up, hooked_b_flipped]
  - [b_front, b_out, keep]
  - [b_out, b_out_quarter, keep]
  - [b_out_quarter, b_out_flipped, keep]
  - [b_out_flipped, b_front_flipped, keep]
  - [a_front, b_front]
  - [a_front_flipped, b_front_flipped]
  - [center_hook, ch_stand_60]
  - [ch_stand_60, ch_stand_70]
  - [ch_stand_70, ch_stand_80]
  - [ch_stand_80, ch_gap_b]
  - [ch_gap_b, ch_swing_1]
  - [ch_swing_1, ch_swing_2]
  - [ch_swing_2, ch_swing_3]
  - [ch_swing_3, ch_swing_4]
  - [ch_swing_4, ch_swing_5]
  - [ch_swing_5, ch_swing_6]
  - [ch_swing_6, ch_swing_7]
  - [ch_swing_7, ch_swing_8]
  - [ch_swing_8, ch_swing_9]
  - [ch_swing_9, ch_top_roll]
  - [ch_top_roll, ch_top_gap_a]
  - [ch_top_gap_a, ch_lift_1]
  - [ch_lift_1, ch_lift_2]
  - [ch_lift_2, ch_lift_3]
  - [ch_lift_3, ch_lift_4]
  - [ch_lift_4, ch_lift_5]
  - [ch_lift_5, ch_lift_6]
  - [ch_lift_6, ch_lift_7]
  - [ch_lift_7, ch_front]
  - [center_hook_flipped, ch_stand_60_flipped]
  - [ch_stand_60_flipped, ch_stand_70_flipped]
  - [ch_stand_70_flipped, ch_stand_80_flipped]
  - [ch_stand_80_flipped, ch_gap_b_flipped]
  - [ch_gap_b_flipped, ch_swing_1_flipped]
  - [ch_swing_1_flipped, ch_swing_2_flipped]
  - [ch_swing_2_flipped, ch_swing_3_flipped]
  - [ch_swing_3_flipped, ch_swing_4_flipped]
  - [ch_swing_4_flipped, ch_swing_5_flipped]
  - [ch_swing_5_flipped, ch_swing_6_flipped]
  - [ch_swing_6_flipped, ch_swing_7_flipped]
  - [ch_swing_7_flipped, ch_swing_8_flipped]
  - [ch_swing_8_flipped, ch_swing_9_flipped]
  - [ch_swing_9_flipped, ch_top_roll_flipped]
  - [ch_top_roll_flipped, ch_top_gap_a_flipped]
  - [ch_top_gap_a_flipped, ch_lift_1_flipped]
  - [ch_lift_1_flipped, ch_lift_2_flipped]
  - [ch_lift_2_flipped, ch_lift_3_flipped]
  - [ch_lift_3_flipped, ch_lift_4_flipped]
  - [ch_lift_4_flipped, ch_lift_5_flipped]
  - [ch_lift_5_flipped, ch_lift_6_flipped]
  - [ch_lift_6_flipped, ch_lift_7_flipped]
  - [ch_lift_7_flipped, ch_front_flipped]
  - [ch_front_flipped, side_a_far]
  - [side_a_far, side_a_near]
  - [side_a_near, ch_front]
  - [ch_front, a_front]
  - [b_front, side_b_near, keep]
  - [side_b_near, side_b_far, keep]
  - [side_b_far, side_a_far, keep]
  - [a_front, above_table_right]
  - [b_front, above_table_left]
  - [above_table_right, over_table_right, keep]
  - [over_table_right, table_right, keep]
  - [above_table_left, over_table_left, keep]
  - [over_table_left, table_left, keep]
