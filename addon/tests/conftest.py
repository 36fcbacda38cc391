# SPDX-License-Identifier: GPL-3.0-or-later
"""bpy-free tests of the add-on: /usr/bin/python3 -m pytest addon/tests"""
import os
import sys

sys.dont_write_bytecode = True   # keep addon/pencilvox free of __pycache__

ADDON_PARENT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REPO = os.path.dirname(ADDON_PARENT)
if ADDON_PARENT not in sys.path:
    sys.path.insert(0, ADDON_PARENT)
