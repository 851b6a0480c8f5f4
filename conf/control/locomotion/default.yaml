# conf/control/locomotion: see pipeline/control/locomotion/config.py
