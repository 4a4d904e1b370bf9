"""Named registries that refuse duplicates: one per extension point (robots, engines, ...).

`Registry` holds items already built; `Plugins` holds where each item lives
("package.module:attribute") and imports it at its first use, so a name can be listed and
checked (CLI choices, settings, scenario files) without loading what implements it.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Generic, TypeVar

T = TypeVar("T")


class Registry(Generic[T]):
    """Items by name; registering a name twice is an error, and lookups name the known ones."""

    def __init__(self, what: str):
        self.what = what
        """What the items are, for messages ("planner engine")."""
        self._items: dict[str, T] = {}

    def add(self, name: str, item: T) -> T:
        """Register an item under a name (once)."""
        if name in self._items:
            raise ValueError(f"{self.what} {name!r} is already registered")
        self._items[name] = item
        return item

    def get(self, name: str) -> T:
        """The item for a name, or a KeyError naming the known ones."""
        try:
            return self._items[name]
        except KeyError:
            raise KeyError(self.unknown(name)) from None

    def check(self, name: str) -> str:
        """The name if it is registered, else a ValueError naming the known ones (validators)."""
        if name not in self:
            raise ValueError(self.unknown(name))
        return name

    def check_all(self, names: str) -> str:
        """Comma-separated names, each registered (a ValueError names the first unknown)."""
        parts = [n.strip() for n in names.split(",")]
        if not all(parts):
            raise ValueError(f"an empty {self.what} name in {names!r}")
        for n in parts:
            self.check(n)
        return ",".join(parts)

    def unknown(self, name: str) -> str:
        """The message for a name that is not registered."""
        return f"unknown {self.what} {name!r} (known: {', '.join(self.names())})"

    def names(self) -> list[str]:
        """The registered names, sorted."""
        return sorted(self._items)

    def __contains__(self, name: object) -> bool:
        return name in self._items

    def __iter__(self) -> Iterator[str]:
        return iter(self._items)

    def __len__(self) -> int:
        return len(self._items)

    def __getitem__(self, name: str) -> T:
        return self.get(name)


@dataclass(frozen=True)
class Plugin:
    """One implementation, named by where it lives; imported only when loaded."""

    target: str
    """"package.module:attribute"."""
    summary: str = ""
    """One line for help texts and menus."""

    def load(self) -> object:
        """Import the module and return the attribute (an ImportError names the target)."""
        module, _, attribute = self.target.partition(":")
        try:
            return getattr(importlib.import_module(module), attribute)
        except AttributeError:
            raise ImportError(f"{self.target}: {module} has no {attribute!r}") from None


class Plugins(Registry[Plugin]):
    """An extension point's names, each with where its implementation lives and a default."""

    def __init__(self, what: str, default: str):
        super().__init__(what)
        self.default = default
        """The name used unless a setting chooses another (it must be declared)."""

    def declare(self, name: str, target: str, summary: str = "") -> Plugin:
        """Register an implementation by its "package.module:attribute" (once)."""
        if ":" not in target:
            raise ValueError(f"{self.what} {name!r}: target {target!r} is not module:attribute")
        return self.add(name, Plugin(target, summary))

    def load(self, name: str) -> object:
        """The implementation registered under name, imported now if it was not yet."""
        return self.get(name).load()

    def load_class(self, name: str, base: type[T]) -> type[T]:
        """The class registered under name, which must derive from base."""
        cls = self.load(name)
        if not (isinstance(cls, type) and issubclass(cls, base)):
            raise TypeError(f"{self.what} {name!r}: {self.get(name).target} is not a "
                            f"{base.__name__}")
        return cls

    def help(self) -> str:
        """Every name with its summary, default marked: "mocap (default): ...; rgbd: ..."."""
        return "; ".join(f"{n}{' (default)' if n == self.default else ''}: {self[n].summary}"
                         for n in self.names())
