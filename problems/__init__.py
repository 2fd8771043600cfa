"""The problem files (TOML), shipped inside the package as ``basebot_plan._problems`` (see pyproject.toml).

This file makes the folder a regular package: setuptools' editable install cannot map a namespace
package nested in ``basebot_plan``, so without it the files are not found after ``pip install -e .``.
"""
