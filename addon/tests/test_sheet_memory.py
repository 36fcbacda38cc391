# SPDX-License-Identifier: GPL-3.0-or-later
"""The blank sheet's bake memory that the presets' tooltips and the Paper
panel show: the native guard's estimate, bigger for bigger sheets."""
import pytest

from pencilvox.core import drawing_doc as dd
from pencilvox.core import sheet_memory


@pytest.fixture(scope="module")
def pv():
    return pytest.importorskip("_pencilvox")


def test_the_paper_sizes_grow_with_the_sheet_and_state_their_voxels(pv):
    needs = [sheet_memory.blank_bake_bytes(pv, name, size, 6, dd.PRESET_VOXEL_SIZES[name])
             for name, _label, size, _desc in dd.PAPER_PRESETS if name in ("a6", "a5", "a4")]
    assert needs == sorted(needs) and needs[0] > 200 * 2 ** 20
    # The A4 preset is 210 x 297 mm.
    size = dict((p[0], p[2]) for p in dd.PAPER_PRESETS)["a4"]
    assert [round(v * dd.PRESET_VOXEL_SIZES["a4"]) for v in size] == [210, 297]
    text = sheet_memory.preset_tooltip(pv, "a4", size, "A4")
    assert text.startswith("A4. Sets the sheet to 5250 x 7425 voxels of 0.04 mm; a blank bake needs about ")
    need = sheet_memory.blank_bake_bytes(pv, "a4", size, 6, dd.PRESET_VOXEL_SIZES["a4"])
    assert text.endswith("needs about " + sheet_memory.in_words(need)), text


def test_without_the_module_or_for_a_refused_sheet_there_is_no_figure(pv):
    assert sheet_memory.blank_bake_bytes(None, "a4", (5250, 7425), 6, 0.04) is None
    assert sheet_memory.blank_bake_bytes(pv, "a4", (5250, 7425), 6, 0.001) is None   # under the voxel range
    assert sheet_memory.preset_tooltip(None, "small", (256, 192), "Small") == \
        "Small. Sets the sheet to 256 x 192 voxels of 0.02 mm"


def test_in_words():
    assert sheet_memory.in_words(3 * 2 ** 30) == "3.0 GiB"
    assert sheet_memory.in_words(412 * 2 ** 20) == "412 MiB"
