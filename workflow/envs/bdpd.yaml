# Software environment of every rule: the bdpd package and its dependencies.
# Only used with `--sdm conda`; the usual way is `pip install -e .` into a venv.
channels:
  - conda-forge
dependencies:
  - python>=3.11
  - pip
  - numba>=0.60  # bdpd.vbi.kernels (also a pip dependency of bdpd)
  - pip:
      - -e ../..
