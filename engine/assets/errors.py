"""The one error type every model loader raises."""

from __future__ import annotations


class ModelLoadError(ValueError):
    """A model file could not be loaded.

    The message always names the file, the element (XML element, JSON path or
    array) and what was wrong with it.
    """

    def __init__(self, path: object, where: str, problem: str) -> None:
        self.path = str(path)
        self.where = where
        self.problem = problem
        super().__init__(f"{self.path}: {where}: {problem}")
