# @package _global_
# Laptop-CPU scale: what `dvc repro` runs. Stage groups hold these values already.
profile_name: default
