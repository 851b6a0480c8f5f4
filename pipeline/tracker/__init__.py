"""The contact-aware whole-body tracker (``train_tracker``): reference HOI clips executed by a
learned policy in MuJoCo physics (docs/tracker.md)."""
