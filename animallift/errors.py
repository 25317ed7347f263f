"""The project's exception hierarchy: every user-facing failure is one of these, with a one-line message
that names the problem and the fix."""


class AnimalLiftError(Exception):
    """Base of every error the CLI turns into a one-line message and a non-zero exit code."""


class TopologyMismatchError(AnimalLiftError):
    """An artifact or checkpoint was made for another canonical template (topology digest differs)."""


class InputError(AnimalLiftError):
    """A user-supplied file or argument is unusable (unreadable image, bad flag value, ...)."""
