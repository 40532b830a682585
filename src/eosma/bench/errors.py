"""The experiment runner's errors: each is reported in one line with exit status 2."""


class BenchError(ValueError):
    """Bad input to the experiment runner; reported in one line (exit status 2)."""


class SpecError(BenchError):
    """A bad experiment spec or option; the message says what and where."""
