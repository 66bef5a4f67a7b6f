"""Errors of the bridge library.

Every failure the library reports is a :class:`BridgeError` with a short machine
``code`` (for service responses and the CLI's exit message) and a human message.
The nodes turn them into ``success=false`` plus ``message``.
"""


class BridgeError(Exception):
    """Base class: ``code`` (str) plus a human-readable message."""

    code = "error"

    def __init__(self, message, code=None):
        super(BridgeError, self).__init__(message)
        self.message = str(message)
        if code is not None:
            self.code = code

    def __str__(self):
        return "%s: %s" % (self.code, self.message)


class ConfigError(BridgeError):
    """Bad or missing configuration (unknown key, wrong type, missing API key)."""

    code = "config"


class BackendError(BridgeError):
    """A model backend failed after all retries (HTTP error, timeout, connection)."""

    code = "backend"


class BackendTimeout(BackendError):
    """The model did not answer within the configured timeout (after retries)."""

    code = "timeout"


class AnswerError(BridgeError):
    """A model answered, but the answer was refused (not a valid program / JSON)."""

    code = "bad_answer"


class ProgramError(AnswerError):
    """A goal program was refused by the strict validator (names what was found)."""

    code = "bad_program"


class InstructionError(BridgeError):
    """The offline rule parser found no goal it understands in an instruction."""

    code = "bad_instruction"


class GroundingError(BridgeError):
    """An object word could not be grounded on the map (no cluster passed)."""

    code = "grounding"


class GoalError(BridgeError):
    """No goal pose could be computed (no free cell with clearance, ...)."""

    code = "goal"


class MapFormatError(BridgeError):
    """An E2Map directory is missing, damaged or inconsistent with its header."""

    code = "map_format"


class EncoderError(BridgeError):
    """The text encoder could not be loaded or run."""

    code = "encoder"
