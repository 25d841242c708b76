"""Where a URDF's ``package://NAME/...`` files are: ROS package folders found as ROS finds them.

A URDF names its meshes ``package://NAME/path``. ROS resolves NAME to a package
folder (one with a ``package.xml`` naming it, usually also called NAME) from its
environment; Pinocchio wants the folder *above* the package. Users guess that
folder wrong (``--package-dir`` naming the package itself, or the robots
folder), so this module looks where a ROS user's files are, in this order:

1. each ``--package-dir`` (``package_dirs``): the folder itself when it is the
   package, or its child ``NAME``;
2. ``ROS_PACKAGE_PATH`` (ROS 1; ``:``-separated): each entry the same way;
3. ``AMENT_PREFIX_PATH`` (ROS 2): ``PREFIX/share/NAME``;
4. the URDF's own ancestors: the nearest one that is the package (a URDF lives
   inside its package, ``NAME/urdf/robot.urdf``) or holds a child ``NAME``.

A folder *is* package NAME when it is called NAME (what Pinocchio and most
URDFs go by: example-robot-data's folder is ``example-robot-data``, its
``package.xml`` says ``example_robot_data``) or its ``package.xml`` says
``<name>NAME</name>``. A package that none of
these places holds is refused with what was searched and a hint to
``--package-dir``.
"""

from __future__ import annotations

import os
import re
import xml.etree.ElementTree as ElementTree

from robots.exceptions import RobotsError

_PACKAGE_URI = re.compile(r"package://([^/\s\"']+)/")


def package_names(urdf_text: str) -> list[str]:
    """The package names a URDF's ``package://`` URIs use, in order of first use."""
    return list(dict.fromkeys(_PACKAGE_URI.findall(urdf_text)))


def _declared_name(folder: str) -> str | None:
    """The ``<name>`` in ``folder/package.xml``, or None without a readable one."""
    try:
        return ElementTree.parse(os.path.join(folder, "package.xml")).getroot().findtext("name")
    except (OSError, ElementTree.ParseError):
        return None


def _is_package(folder: str, name: str) -> bool:
    if not os.path.isdir(folder):
        return False
    if os.path.basename(folder.rstrip(os.sep)) == name:
        return True
    declared = _declared_name(folder)
    return declared is not None and declared.strip() == name


def _in(folder: str, name: str) -> str | None:
    """The package ``name`` at ``folder`` itself or as its child, else None."""
    for candidate in (folder, os.path.join(folder, name)):
        if _is_package(candidate, name):
            return os.path.realpath(candidate)
    return None


def _ancestors(path: str):
    folder = os.path.dirname(os.path.realpath(path))
    while True:
        yield folder
        parent = os.path.dirname(folder)
        if parent == folder:
            return
        folder = parent


def search_places(urdf_path: str, package_dirs, environ=os.environ) -> list[tuple[str, list[str]]]:
    """(label, folders) in search order (module docstring)."""
    split = [p for p in environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
    ament = [os.path.join(p, "share") for p in environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    return [("--package-dir", [os.path.realpath(d) for d in package_dirs]),
            ("ROS_PACKAGE_PATH", split), ("AMENT_PREFIX_PATH", ament),
            ("the URDF's folders", list(_ancestors(urdf_path)))]


def find_packages(urdf_path: str, urdf_text: str, package_dirs=(), environ=os.environ) -> dict[str, str]:
    """``{NAME: package folder}`` for every package the URDF names.

    Raises :class:`~robots.exceptions.RobotsError` naming the first package
    not found, where it was looked for, and ``--package-dir``.
    """
    places = search_places(urdf_path, package_dirs, environ)
    found = {}
    for name in package_names(urdf_text):
        folder = next((hit for _, folders in places for f in folders if (hit := _in(f, name))), None)
        if folder is None:
            searched = "; ".join(f"{label}: {', '.join(folders) if folders else '(none)'}"
                                 for label, folders in places[:3])
            raise RobotsError(
                f"{urdf_path}: package://{name}/ not found: no folder is package '{name}' "
                f"(a folder called {name}, or a package.xml naming it) in {searched}; nor is the "
                f"URDF inside it. Pass --package-dir DIR with DIR the package folder or the "
                f"folder that holds {name}/", file=urdf_path, key="--package-dir")
        found[name] = folder
    return found


def resolve_urdf(urdf_path: str, urdf_text: str, folders: dict[str, str]) -> str:
    """The URDF text with every ``package://NAME/`` replaced by its folder's
    absolute path (``folders`` from :func:`find_packages`), every such file
    checked to exist (a missing mesh is named)."""

    def absolute(match: re.Match) -> str:
        return folders[match.group(1)] + "/"

    for uri in dict.fromkeys(re.findall(r"package://[^\"'\s<>]+", urdf_text)):
        path = _PACKAGE_URI.sub(absolute, uri)
        if not os.path.isfile(path):
            raise RobotsError(f"{urdf_path}: {uri} is not a file (package folder "
                              f"{folders[_PACKAGE_URI.match(uri).group(1)]}, looked for {path})",
                              file=urdf_path)
    return _PACKAGE_URI.sub(absolute, urdf_text)


def pinocchio_package_dirs(folders: dict[str, str]) -> list[str]:
    """The folders above each package, as Pinocchio's ``package_dirs`` wants them."""
    return list(dict.fromkeys(os.path.dirname(folder) for folder in folders.values()))
