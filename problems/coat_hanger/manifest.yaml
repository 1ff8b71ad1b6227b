format: tangle-problem-class
version: 1
name: coat_hanger
description: a wire coat hanger on a closet rail under a shelf, beside a second hanger (the paper's Fig. 1)
scene: scene.yaml
problems: [lift_off.yaml, turn_around.yaml, move_past.yaml]
