# Conda environment for every rule (for `snakemake --sdm conda`, e.g. on a cluster whose
# nodes lack the project's venv). The Python packages come from the hashed pip lock,
# the same one the README's venv uses.
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - --require-hashes
      - -r ../../environment.lock
