"""Errors that DemoBot reports to the user as one line (see demobot.app), not as a traceback."""


class DemoBotError(Exception):
    """Base of every user-facing error: the message names the file, field or plug-in at fault."""


class ConfigError(DemoBotError):
    """A config value, task file or asset is missing or malformed."""


class ContractError(DemoBotError):
    """A plug-in does not satisfy the contract of its registry."""
