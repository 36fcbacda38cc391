# SPDX-License-Identifier: GPL-3.0-or-later
"""Layer calls that Grease Pencil v2 and v3 spell the same (v2.py and v3.py
re-export them as part of the adapter interface)."""


def get_layer(gpd, name):
    return gpd.layers.get(name)


def new_layer(gpd, name):
    return gpd.layers.new(name, set_active=False)


def remove_layer(gpd, layer):
    gpd.layers.remove(layer)


def active_layer(gpd):
    return gpd.layers.active


def set_active_layer(gpd, layer):
    gpd.layers.active = layer
