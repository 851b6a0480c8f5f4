# conf/control/collision: see pipeline/control/collision/config.py
