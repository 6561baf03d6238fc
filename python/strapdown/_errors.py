"""The package's exceptions. The C++ core raises them (python/src/_strapdown.cpp,
``raise``) as the CLI maps its errors to exit statuses: 3 is a ConfigError,
4 a NumericalError, 5 an OutputError. The messages are the CLI's."""

from __future__ import annotations


class StrapdownError(Exception):
    """The base of the package's errors: the message, and where in which file
    the fault is when that is known (1-based ``line`` and ``column``, 0 when
    there is no position; ``file`` empty when there is no file)."""

    def __init__(self, message: str, file: str = "", line: int = 0, column: int = 0):
        super().__init__(message)
        self.file = file
        self.line = line
        self.column = column

    def __reduce__(self):  # pickled whole (a Dask worker's error reaches the caller)
        return (type(self), (str(self), self.file, self.line, self.column), self.__dict__)


class ConfigError(StrapdownError, ValueError):
    """The input is at fault (the CLI's exit 3): a config, a file it names,
    arrays given to Trajectory.from_arrays (then also ``argument`` and
    ``index``), or saved samples that are not of this run."""


class NumericalError(StrapdownError, RuntimeError):
    """The flight left what the model holds (the CLI's exit 4): a state
    that is not finite, a trajectory below the surface, targeting that
    does not converge."""


class OutputError(StrapdownError, RuntimeError):
    """An output cannot be written (the CLI's exit 5)."""
