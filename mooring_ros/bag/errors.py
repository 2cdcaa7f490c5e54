"""The bag layer's error."""


class BagError(OSError):
    """A bag cannot be written or read."""
