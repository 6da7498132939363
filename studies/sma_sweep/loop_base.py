"""What every inner loop shares."""


class RunFailed(RuntimeError):
    """A run an FMU refused (fmi2Discard, fmi2Error, fmi2Fatal); the message says which call
    and what the FMU logged."""
