# SPDX-License-Identifier: GPL-3.0-or-later
"""Which sheets the viewport shows as volumes, and the size of the sheet plane's preview."""
from pencilvox.core import drawing_doc as dd
from pencilvox.core import viewport


def test_the_table1_sheets_fit_and_the_paper_sizes_do_not():
    sizes = dict((p[0], p[2]) for p in dd.PAPER_PRESETS)
    assert viewport.volume_fits(*sizes["table1-1"], 10)
    assert viewport.too_big_line(*sizes["table1-1"], 10) is None
    for name in ("a6", "a5", "a4", "a3"):
        assert not viewport.volume_fits(*sizes[name], 10), name
        assert viewport.too_big_line(*sizes[name], 10).startswith("%d x %d voxels" % tuple(sizes[name]))
    assert viewport.volume_fits(2048, 2048, 2048) and not viewport.volume_fits(2049, 16, 16)


def test_the_preview_keeps_a_pixel_per_column_up_to_its_cap_and_the_aspect_beyond():
    assert viewport.preview_size(2480, 1536) == (2480, 1536)
    w, h = viewport.preview_size(5250, 7425)
    assert h == viewport.PREVIEW_MAX_SIDE and abs(w / h - 5250 / 7425) < 1e-3
    assert viewport.preview_size(1, 100000) == (1, viewport.PREVIEW_MAX_SIDE)
