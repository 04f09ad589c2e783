"""Pure maths on numpy arrays, batched over leading axes (see :mod:`engine` for conventions)."""
