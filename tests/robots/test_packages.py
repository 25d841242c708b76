"""package:// resolution (robots.packages) against folder trees laid out as ROS users have them."""

import os
import shutil

import pytest

from robots.arms import load_urdf_arm
from robots.exceptions import RobotsError
from robots.packages import find_packages, package_names, resolve_urdf

URDF = """<robot name="r">
  <link name="a"><visual><geometry><mesh filename="package://my_robot/meshes/a.stl"/></geometry></visual></link>
  <link name="b"><collision><geometry><mesh filename="package://other_pkg/b.stl"/></geometry></collision></link>
  <link name="c"><visual><geometry><mesh filename="package://my_robot/meshes/a.stl"/></geometry></visual></link>
</robot>"""


def _package(root, name, folder_name=None, files=()):
    folder = root / (folder_name or name)
    folder.mkdir(parents=True)
    (folder / "package.xml").write_text(f"<package format='3'><name>{name}</name></package>")
    for relative in files:
        (folder / relative).parent.mkdir(parents=True, exist_ok=True)
        (folder / relative).write_text("solid x\nendsolid x\n")
    return folder


def test_package_names_in_order_of_first_use():
    assert package_names(URDF) == ["my_robot", "other_pkg"]


def test_each_place_a_ros_user_keeps_packages(tmp_path):
    # my_robot: the URDF inside it (ancestor); other_pkg: on ROS_PACKAGE_PATH, in an
    # ament prefix, or named by --package-dir (the package itself or the folder above).
    own = _package(tmp_path / "ws" / "src", "my_robot", files=["meshes/a.stl"])
    (own / "urdf").mkdir()
    urdf = own / "urdf" / "r.urdf"
    urdf.write_text(URDF)
    other = _package(tmp_path / "elsewhere", "other_pkg", folder_name="other_pkg-main", files=["b.stl"])
    as_package_xml_says = {"ROS_PACKAGE_PATH": str(other)}
    found = find_packages(str(urdf), URDF, (), as_package_xml_says)
    assert found == {"my_robot": str(own.resolve()), "other_pkg": str(other.resolve())}
    ament = _package(tmp_path / "install" / "share", "other_pkg", files=["b.stl"])
    found = find_packages(str(urdf), URDF, (), {"AMENT_PREFIX_PATH": f"/nowhere:{tmp_path / 'install'}"})
    assert found["other_pkg"] == str(ament.resolve())
    for given in (other, other.parent / "other_pkg-main"):
        assert find_packages(str(urdf), URDF, (str(given),), {})["other_pkg"] == str(other.resolve())
    # --package-dir comes first: it wins over the environment.
    assert find_packages(str(urdf), URDF, (str(other),), {"AMENT_PREFIX_PATH": str(tmp_path / "install")}
                         )["other_pkg"] == str(other.resolve())
    resolved = resolve_urdf(str(urdf), URDF, find_packages(str(urdf), URDF, (str(other),), {}))
    assert "package://" not in resolved and f'filename="{other.resolve()}/b.stl"' in resolved


def test_a_package_nowhere_names_the_flag_and_what_was_searched(tmp_path):
    urdf = tmp_path / "r.urdf"
    urdf.write_text(URDF)
    with pytest.raises(RobotsError) as error:
        find_packages(str(urdf), URDF, (str(tmp_path / "guess"),), {"ROS_PACKAGE_PATH": "/opt/ros/x"})
    message = str(error.value)
    assert "package://my_robot/" in message and "--package-dir" in message
    assert str(tmp_path / "guess") in message and "/opt/ros/x" in message and error.value.key == "--package-dir"


def test_a_missing_mesh_is_named(tmp_path):
    own = _package(tmp_path, "my_robot", files=["meshes/a.stl"])
    other = _package(tmp_path, "other_pkg")
    urdf = own / "r.urdf"
    with pytest.raises(RobotsError, match=r"package://other_pkg/b.stl is not a file"):
        resolve_urdf(str(urdf), URDF, {"my_robot": str(own), "other_pkg": str(other)})


def test_an_example_robot_data_urdf_copied_out_loads_from_its_own_ancestors(tmp_path, monkeypatch):
    # The case: ur10_robot.urdf with package://example-robot-data/ meshes and no
    # --package-dir. A copy of the package (meshes linked) in a fresh tree finds itself.
    import example_robot_data

    share = os.path.realpath(os.path.join(os.path.dirname(example_robot_data.load("ur10").urdf),
                                          "..", "..", ".."))
    copy = tmp_path / "example-robot-data" / "robots" / "ur_description"
    (copy / "urdf").mkdir(parents=True)
    os.symlink(os.path.join(share, "robots", "ur_description", "meshes"), copy / "meshes")
    shutil.copy(os.path.join(share, "robots", "ur_description", "urdf", "ur10_robot.urdf"), copy / "urdf")
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    arm = load_urdf_arm(str(copy / "urdf" / "ur10_robot.urdf"), "tool0")
    meshes = [g.meshPath for g in arm.collision_model.geometryObjects if g.meshPath.endswith(".stl")]
    assert meshes and all(path.startswith(str(tmp_path.resolve())) for path in meshes)
    assert arm.package_dirs == [str(tmp_path.resolve())] and arm.nq == 6
