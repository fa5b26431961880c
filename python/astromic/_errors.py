"""Exceptions raised by the astromic package."""


class Error(Exception):
    """Base class of every astromic error."""


class ConfigError(Error, ValueError):
    """A config (or an override, or a plugin parameter) is invalid.

    ``issues`` lists every problem found, each a dict with ``file``, ``line``,
    ``column``, ``key`` and ``message``; ``file``, ``line``, ``column`` and
    ``key`` are those of the first one.
    """

    def __init__(self, message, issues=()):
        super().__init__(message)
        self.issues = list(issues)
        first = self.issues[0] if self.issues else {}
        self.file = first.get("file", "")
        self.line = first.get("line", 0)
        self.column = first.get("column", 0)
        self.key = first.get("key", "")


class ConvergenceError(Error, RuntimeError):
    """A numerical procedure did not reach its tolerance; no number is returned."""


class DomainError(Error, ValueError):
    """A valid request that a model cannot evaluate (outside its domain)."""


class PluginError(Error, LookupError):
    """A plugin is missing, of the wrong kind, or failed to load."""


class ResultsDestinationError(Error, OSError):
    """The results folder cannot be used: not astromic's own folder (never
    replaced, even with ``force``), a concurrent run, a bad path."""


class ResultsExistError(ResultsDestinationError, FileExistsError):
    """The results folder exists and ``force`` was not given."""
