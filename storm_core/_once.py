"""``once``: a value computed on first access and kept on the instance (``functools.cached_property``
without its lock).

Python 3.11's ``cached_property`` takes a lock on every first access (a third of a microsecond), which an
analysis read at once pays some twenty times; a result computed twice by two threads is the same value,
so the lock buys nothing here (Python 3.12 dropped it). Like ``cached_property`` it is a non-data
descriptor: once the value is in the instance's ``__dict__`` the attribute is a plain lookup, and it
works on frozen dataclasses (it writes the ``__dict__``, not through ``__setattr__``).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Generic, TypeVar, overload

_T = TypeVar("_T")


class once(Generic[_T]):  # noqa: N801 - a decorator, named as functools.cached_property is
    """Decorate a method ``f(self) -> T``: ``obj.f`` is ``f(obj)``, computed on first access and kept."""

    def __init__(self, func: Callable[[Any], _T]) -> None:
        self.func = func
        self.name = func.__name__
        self.__doc__ = func.__doc__

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name

    @overload
    def __get__(self, obj: None, owner: type | None = None) -> once[_T]: ...

    @overload
    def __get__(self, obj: object, owner: type | None = None) -> _T: ...

    def __get__(self, obj: object | None, owner: type | None = None) -> once[_T] | _T:
        if obj is None:
            return self
        value = obj.__dict__[self.name] = self.func(obj)
        return value
