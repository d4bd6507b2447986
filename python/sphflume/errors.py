"""Exceptions that reach the user as one clear message."""


class CaseError(ValueError):
    """A case file or override is invalid. The message names the field and value."""


class SimulationError(RuntimeError):
    """A run stopped because the numerics failed (NaN, dt collapse, lost particles)."""

    def __init__(self, message: str, time: float | None = None):
        super().__init__(message)
        self.time = time


class RunInterrupted(RuntimeError):
    """A run stopped on SIGINT or SIGTERM; the file says "interrupted" and a checkpoint
    lets --resume continue it."""

    def __init__(self, message: str, signum: int):
        super().__init__(message)
        self.signum = signum
