# The ring-and-card problem class of the paper (section III): a ring with a missing arc
# around a fixed card with two holes. Format: docs/scene-format.md (problem class manifest).
format: tangle-problem-class
version: 1
name: ring_card
description: a ring with a missing arc around a card with two holes (the paper's test class)
scene: scene.yaml
problems:
  # `reference`: the paper's Table I (five runs each): mean and standard deviation of the
  # planning time, and its "Avg grasp count" (the caption: grasp switches).
  - {file: takeout.yaml, reference: {source: "paper, Table I", time_mean_s: 85.6, time_std_s: 16.2, grasp_count: 4}}
  - {file: flip_reinsert.yaml, reference: {source: "paper, Table I", time_mean_s: 91.2, time_std_s: 26.9, grasp_count: 7}}
  - {file: change_hole.yaml, reference: {source: "paper, Table I", time_mean_s: 65.8, time_std_s: 29.2, grasp_count: 3}}
  - {file: center_hook.yaml, reference: {source: "paper, Table I", time_mean_s: 182.0, time_std_s: 27.5, grasp_count: 19}}
# Scenes the stored roadmap is benchmarked in besides its own (tangle bench roadmap).
changed_scenes: [changed/card_moved.yaml, changed/card_turned.yaml, changed/extra_obstacle.yaml]
