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
  - caption: Reference
    chapters:
      - file: symbols
