"""Package list for setuptools: the code plus the top-level data folders mapped into the wheel."""
from setuptools import find_packages, setup

packages = find_packages(include=["sim2d3d", "sim2d3d.*"]) + ["sim2d3d._data.assets", "sim2d3d._data.scenes"]
setup(
    packages=packages,
    package_dir={"sim2d3d._data.assets": "assets", "sim2d3d._data.scenes": "scenes"},
)
