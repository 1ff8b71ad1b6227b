format: tangle-problem-class
version: 1
name: keychain
description: a key threaded on a split key ring hung from a rod (the paper's Fig. 1)
scene: scene.yaml
problems: [take_off.yaml, put_on.yaml, turn_over.yaml]
