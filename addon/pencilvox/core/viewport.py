# SPDX-License-Identifier: GPL-3.0-or-later
"""What Blender's 3D viewport can show of a sheet (no bpy).

The viewport draws a volume as one 3D texture of its grid's voxels and gives
up beyond the driver's limit ("Could not allocate 3D texture for volume"):
an A6 postcard at 0.02 mm is 5250 x 7400 columns. Such a volume shows only
its bounds, and the sheet plane textured with the native preview
(preview.update_sheet) shows the drawing. The preview the plane carries is
kept to PREVIEW_MAX_SIDE pixels on its longer side: at one pixel per column
an A4 sheet's float image would take 0.6 GB in Blender and as much again on
the GPU.
"""

# The 3D texture edge every OpenGL 4 driver must accept (GL_MAX_3D_TEXTURE_SIZE
# >= 2048); Mesa's llvmpipe accepts no more.
MAX_3D_TEXTURE_VOXELS = 2048
PREVIEW_MAX_SIDE = 4096


def volume_fits(size_x: int, size_y: int, size_z: int) -> bool:
    """True when a grid of these voxels fits one viewport 3D texture."""
    return max(size_x, size_y, size_z) <= MAX_3D_TEXTURE_VOXELS


def preview_size(size_x: int, size_y: int, max_side: int = PREVIEW_MAX_SIDE):
    """(width, height) of the sheet plane's preview: a pixel per column, or
    the sheet's aspect scaled down to max_side on its longer side."""
    scale = min(1.0, max_side / float(max(size_x, size_y, 1)))
    return max(1, int(round(size_x * scale))), max(1, int(round(size_y * scale)))


def too_big_line(size_x: int, size_y: int, size_z: int):
    """The Paper panel's line for a canvas the viewport cannot show as a volume, else None."""
    if volume_fits(size_x, size_y, size_z):
        return None
    return ("%d x %d voxels: more than the viewport's %d per side; it shows the preview"
            % (size_x, size_y, MAX_3D_TEXTURE_VOXELS))
