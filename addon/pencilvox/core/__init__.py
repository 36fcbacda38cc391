# SPDX-License-Identifier: GPL-3.0-or-later
"""The bpy-free part of the Pencilvox add-on.

Nothing in this package imports ``bpy``: it runs (and is tested) in plain
``/usr/bin/python3 -m pytest addon/tests``.  ``canvas_info`` reads a .vdb's
metadata (pyopenvdb, imported lazily), ``framing`` holds the camera / sun /
resolution math of the render presets, ``optics`` the unit conversions and
Kubelka-Munk helpers, ``transfer`` the paper color transfer function, paper
colors and node-group interfaces the Cycles material is built from,
``postfilter`` the batch renders' reconstruction filter (numpy).
"""
