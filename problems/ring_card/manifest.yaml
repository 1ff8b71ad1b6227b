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
  # CenterHook without the paper's "taken out" (the task this project's CenterHook was before
  # its `via`): no paper numbers to compare with.
  - center_hook_slide.yaml
# Scenes a user's set-up changes (scripts/make_changed_scenes.py writes them): `tangle bench
# scenes` plans the problems in each, `tangle bench roadmap` queries the object level in each.
changed_scenes:
  - changed/card_moved.yaml
  - changed/card_away_10.yaml
  - changed/card_near_10.yaml
  - changed/card_left_10.yaml
  - changed/card_right_10.yaml
  - changed/card_up_10.yaml
  - changed/card_down_10.yaml
  - changed/card_turned.yaml
  - changed/card_turned_45.yaml
  - changed/card_turned_-45.yaml
  - changed/card_tilted_back_15.yaml
  - changed/card_tilted_forward_15.yaml
  - changed/extra_obstacle.yaml
  - changed/pillar_beside.yaml
  - changed/pillar_front.yaml
  - changed/box_arm_path.yaml
  - changed/shelf_above.yaml
  - changed/table_up_5.yaml
  - changed/table_down_5.yaml
  - changed/stand_short_5.yaml
