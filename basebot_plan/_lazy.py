"""Lazy re-exports for the package's ``__init__`` files (PEP 562).

A package lists which submodule holds each public name; nothing is imported until a name is first
used, so ``import basebot_plan`` (and the CLI's ``--help``) does not pay for toppra, scipy or casadi.
"""

from __future__ import annotations

from collections.abc import Callable
from importlib import import_module
from typing import Any


def lazy_exports(
    package: str, exports: dict[str, str], subpackages: tuple[str, ...] = ()
) -> tuple[Callable[[str], Any], Callable[[], list[str]], list[str]]:
    """``(__getattr__, __dir__, __all__)`` for ``package``.

    Args:
        package: the package's ``__name__``.
        exports: public name -> the module holding it, relative to the package (``".ballistics"``).
        subpackages: namespaces reachable as attributes (``"robot"`` for ``basebot_plan.robot``).
    """
    namespace = vars(import_module(package))

    def __getattr__(name: str) -> Any:
        if name in subpackages:
            return import_module(f".{name}", package)
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(import_module(exports[name], package), name)
        namespace[name] = value  # later look-ups skip __getattr__
        return value

    def __dir__() -> list[str]:
        return sorted({*namespace, *exports, *subpackages})

    return __getattr__, __dir__, sorted(exports)
