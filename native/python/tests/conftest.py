# SPDX-License-Identifier: GPL-3.0-or-later
"""Finds the built _pencilvox module: PENCILVOX_MODULE_DIR or build/native/python."""
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
MODULE_DIR = Path(os.environ.get("PENCILVOX_MODULE_DIR", ROOT / "build" / "native" / "python"))
sys.path.insert(0, str(MODULE_DIR))
