"""Errors that reach the user as one clear line and an exit code."""

EXIT_INVALID = 1      # the data is invalid (a finding, a bad argument)
EXIT_UNREADABLE = 2   # a file cannot be opened or parsed


class FurrowError(Exception):
    """An error naming where it happened: file, prim path and property."""

    def __init__(self, message, *, file=None, prim=None, prop=None, exit_code=EXIT_INVALID):
        super().__init__(message)
        self.message = message
        self.file = file
        self.prim = prim
        self.prop = prop
        self.exit_code = exit_code

    def __str__(self):
        where = [str(p) for p in (self.file, self.prim) if p]
        if self.prop:
            where[-1:] = [f"{where[-1]}.{self.prop}" if where else self.prop]
        return ": ".join(where + [self.message])
