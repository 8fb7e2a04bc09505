"""Running from a source checkout without installing: the top-level folders `modules/`,
`protocols/` and `visualizer/` are the subpackages `reactive_gest.modules`, ... (the
installed package maps them the same way, see pyproject's package-dir). Without this,
`python -m reactive_gest` in the repository root would find the folder `reactive_gest/`
and none of the three."""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import importlib.util
import sys
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType

MAPPED = ("modules", "protocols", "visualizer")


class _SourceFolders(importlib.abc.MetaPathFinder):
    def __init__(self, package: str, root: Path) -> None:
        self.names = {f"{package}.{name}": root / name for name in MAPPED}

    def find_spec(
        self, fullname: str, path: Sequence[str] | None, target: ModuleType | None = None
    ) -> importlib.machinery.ModuleSpec | None:
        folder = self.names.get(fullname)
        if folder is None or not (folder / "__init__.py").is_file():
            return None
        return importlib.util.spec_from_file_location(
            fullname, folder / "__init__.py", submodule_search_locations=[str(folder)]
        )


def install(package: str, package_dir: Path) -> None:
    """Map the folders beside `package_dir` when the package does not hold them itself."""
    if all((package_dir / name).exists() for name in MAPPED):
        return  # an installed (or strict editable) copy: the subpackages are inside
    root = package_dir.parent
    if any(isinstance(f, _SourceFolders) for f in sys.meta_path):
        return
    sys.meta_path.append(_SourceFolders(package, root))
