# conf/control/ik: see pipeline/control/ik/config.py
