format: jb-book
root: intro
parts:
  - caption: Environments and representations
    chapters:
      - file: notebooks/00_environments
      - file: notebooks/01_autoencoder
      - file: notebooks/02_priors
      - file: notebooks/03_split_vs_combined
  - caption: Reinforcement learning
    chapters:
      - file: notebooks/04_ppo_from_pixels
      - file: notebooks/05_decoupled_srl
      - file: notebooks/06_poar
  - caption: Beyond the priors
    chapters:
      - file: notebooks/07_domain_resemblance
      - file: notebooks/08_state_graph
  - caption: Experiments
    chapters:
      - file: notebooks/09_results
      - file: notebooks/10_mujoco_arm
  - caption: After POAR
    chapters:
      - file: notebooks/11_after_poar
  - caption: Reference
    chapters:
      - file: notebooks/symbols
      - file: notebooks/glossary
      - file: environments
      - file: library
      - file: experiments
      - file: benchmarks
  - caption: Teaching
    chapters:
      - file: instructors
