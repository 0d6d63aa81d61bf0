"""The one error type the core raises for bad input."""


class GaitAnalogyError(ValueError):
    """Input the core cannot work with; the message says what was expected and what was found."""
