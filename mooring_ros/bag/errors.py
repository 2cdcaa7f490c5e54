"""The bag layer's error."""


from ..core.schema import MooringInputError


class BagError(MooringInputError, OSError):
    """A bag cannot be written or read."""
