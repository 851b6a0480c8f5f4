"""The project's user-facing error type: one line, naming the file and key or field."""


class HoiforgeError(Exception):
    """An error caused by input (config, task, artifact) rather than a bug.

    Entry points print ``error: <message>`` and exit non-zero; no traceback.
    """


class ConfigError(HoiforgeError):
    """A config value is unknown, mistyped, missing or inconsistent."""
