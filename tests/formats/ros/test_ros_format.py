"""ROS map_server maps: the format's rules on images made with Pillow, terrain layers, downsampling, round trips.

Expected values are worked out by hand from map_server's rules (occupancy = 1 - mean/255, strict
thresholds; scale: rint(100 (occ - free) / (occ_th - free)); raw: the grey level itself), not from
mazeplan's output.
"""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from mazeplan import MazeplanError, load_maze, multi_modal, parse_text, save_maze
from mazeplan.formats.ros import read_ros_map, write_ros_map

HEADER = "resolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"


def ros_map(tmp_path, pixels, mode="trinary", negate=0, occ=0.65, free=0.196, image_mode="L", extra="",
            suffix=".pgm"):
    """Write one image row of ``pixels`` and its YAML; returns the YAML path."""
    arr = np.asarray([pixels], dtype=np.uint8)
    Image.fromarray(arr, image_mode).save(tmp_path / f"m{suffix}")
    yaml = tmp_path / "m.yaml"
    yaml.write_text(f"image: m{suffix}\nmode: {mode}\n{HEADER}negate: {negate}\noccupied_thresh: {occ}\n"
                    f"free_thresh: {free}\n{extra}")
    return yaml


def values(yaml_path):
    """The OccupancyGrid values map_server would publish for the map."""
    from mazeplan.formats.ros import occupancy_grid, read_image
    from mazeplan.formats.ros.metadata import parse_map_yaml

    meta, _ = parse_map_yaml(yaml_path.read_text())
    rgb, alpha = read_image(yaml_path.parent / meta.image)
    return occupancy_grid(rgb, alpha, meta)[0].tolist()


def terrain_names(yaml_path, **kw):
    ros = read_ros_map(yaml_path, **kw)
    return [ros.legend[int(c)].name for c in ros.terrain[0]]


def test_trinary_thresholds(tmp_path):
    # occupancy (255 - p) / 255: 0 -> 1.0, 89 -> 0.651 (> 0.65), 90 -> 0.647, 205 -> 0.19608 (> 0.196),
    # 206 -> 0.192, 254 -> 0.004, 255 -> 0.0
    path = ros_map(tmp_path, [0, 89, 90, 150, 205, 206, 254, 255])
    assert values(path) == [100, 100, -1, -1, -1, 0, 0, 0]
    assert terrain_names(path) == ["wall"] * 5 + ["free"] * 3
    assert terrain_names(path, unknown="oil") == ["wall", "wall", "oil", "oil", "oil", "free", "free", "free"]


def test_negate_swaps_black_and_white(tmp_path):
    # occupancy p / 255: 254 -> 0.996, 166 -> 0.651, 165 -> 0.647, 50 -> 0.19608, 49 -> 0.192
    path = ros_map(tmp_path, [255, 254, 166, 165, 50, 49, 0], negate=1)
    assert values(path) == [100, 100, 100, -1, -1, 0, 0]


def test_thresholds_are_strict(tmp_path):
    # black is occupancy exactly 1.0, white exactly 0.0: neither passes a threshold equal to it
    assert values(ros_map(tmp_path, [0, 255], occ=1.0, free=0.0)) == [-1, -1]
    assert values(ros_map(tmp_path, [0, 255], occ=0.99, free=0.01)) == [100, 0]


def test_scale_mode_maps_between_thresholds_linearly(tmp_path):
    # p = 128: occ = 127/255 = 0.49804; (0.49804 - 0.196) / (0.65 - 0.196) = 0.6653 -> 67
    # p = 180: occ = 0.29412; 0.09812 / 0.454 = 0.2161 -> 22; p = 100: occ = 0.60784 -> 0.9071 -> 91
    path = ros_map(tmp_path, [0, 100, 128, 180, 254], mode="scale")
    assert values(path) == [100, 91, 67, 22, 0]
    assert terrain_names(path, unknown="speed_bump") == ["wall", "speed_bump", "speed_bump", "speed_bump", "free"]


def test_scale_mode_transparent_is_unknown(tmp_path):
    pixels = [(0, 255), (254, 255), (254, 254), (0, 0)]  # (grey, alpha)
    path = ros_map(tmp_path, pixels, mode="scale", image_mode="LA", suffix=".png")
    assert values(path) == [100, 0, -1, -1]


def test_trinary_mode_averages_alpha_in(tmp_path):
    # (3 * 254 + 255) / 4 = 254.25 -> occ 0.003 free; (3 * 254 + 0) / 4 = 190.5 -> occ 0.253 unknown;
    # (3 * 0 + 255) / 4 = 63.75 -> occ 0.75 occupied
    path = ros_map(tmp_path, [(254, 255), (254, 0), (0, 255)], image_mode="LA", suffix=".png")
    assert values(path) == [0, -1, 100]


def test_raw_mode_is_the_grey_level(tmp_path):
    path = ros_map(tmp_path, [0, 37, 100, 101, 255], mode="raw", negate=1)  # raw ignores negate
    assert values(path) == [0, 37, 100, -1, -1]
    # for planning a raw value is a percentage against the thresholds: 37 % is between 19.6 % and 65 %
    assert terrain_names(path, unknown="oil") == ["free", "oil", "wall", "oil", "oil"]


def test_colour_is_the_mean_of_rgb(tmp_path):
    # (255, 0, 0): mean 85 -> occ 0.667 occupied; (0, 255, 255): 170 -> 0.333 unknown; (255, 255, 252): 254 free
    path = ros_map(tmp_path, [(255, 0, 0), (0, 255, 255), (255, 255, 252)], image_mode="RGB", suffix=".png")
    assert values(path) == [100, -1, 0]


def test_terrain_layer_paints_by_colour(tmp_path):
    path = ros_map(tmp_path, [254, 254, 254, 254, 0])
    layer = np.zeros((1, 5, 4), dtype=np.uint8)
    layer[0, 1] = (0xFF, 0x8C, 0x00, 255)  # built-in speed bump colour
    layer[0, 2] = (0xFF, 0x33, 0xCC, 255)  # built-in oil colour
    layer[0, 3] = (10, 20, 30, 255)
    Image.fromarray(layer, "RGBA").save(tmp_path / "t.png")
    assert terrain_names(path, terrain_image=tmp_path / "t.png") == ["free", "speed_bump", "oil", "free", "wall"]
    assert terrain_names(path, terrain_image=tmp_path / "t.png", colors={"oil": "#0a141e"}) == [
        "free", "speed_bump", "free", "oil", "wall"]


def test_custom_terrain_from_the_yaml_paints_the_map_image(tmp_path):
    extra = ("mazeplan:\n  unknown: mud\n  terrain:\n"
             "  - {name: mud, color: '#8b4513', symbol: m, passable: true, penalty: -3, slip: 0.1}\n")
    path = ros_map(tmp_path, [(0x8B, 0x45, 0x13), (254, 254, 254), (128, 128, 128)], image_mode="RGB",
                   suffix=".png", extra=extra)
    ros = read_ros_map(path)
    mud = ros.legend[ros.legend.code("mud")]
    assert (mud.penalty, mud.slip, mud.symbol) == (-3.0, 0.1, "m")
    assert [ros.legend[int(c)].name for c in ros.terrain[0]] == ["mud", "free", "mud"]


def test_downsampling_keeps_walls_and_terrain_from_the_lower_left(tmp_path):
    # 3 x 5 pixels, cells of 2: blocks start at the lower-left pixel, so the top row and the right column
    # form partial blocks; a block with a wall is a wall, else its commonest non-free terrain, else free
    grid = np.full((3, 5), 254, dtype=np.uint8)
    grid[2, 0] = 0  # bottom-left pixel occupied
    grid[0, 4] = 0  # top-right pixel occupied
    Image.fromarray(grid, "L").save(tmp_path / "m.pgm")
    layer = np.zeros((3, 5, 4), dtype=np.uint8)
    layer[1, 2] = layer[2, 3] = (0xFF, 0x33, 0xCC, 255)
    Image.fromarray(layer, "RGBA").save(tmp_path / "t.png")
    (tmp_path / "m.yaml").write_text(f"image: m.pgm\n{HEADER}negate: 0\noccupied_thresh: 0.65\n"
                                     "free_thresh: 0.196\n")
    ros = read_ros_map(tmp_path / "m.yaml", terrain_image=tmp_path / "t.png", cell_size=0.1)
    names = [[ros.legend[int(c)].name for c in row] for row in ros.terrain]
    assert names == [["free", "free", "wall"], ["wall", "oil", "free"]]
    assert (ros.frame.rows, ros.frame.cols, ros.frame.resolution, ros.frame.origin) == (2, 3, 0.1, (0.0, 0.0, 0.0))


def test_cell_size_must_be_a_multiple_of_the_resolution(tmp_path):
    path = ros_map(tmp_path, [254, 254])
    with pytest.raises(MazeplanError, match="not a whole multiple of the map's resolution 0.05"):
        read_ros_map(path, cell_size=0.12)


def test_endpoints_in_metres_follow_origin_and_resolution(tmp_path):
    Image.fromarray(np.full((4, 6), 254, dtype=np.uint8), "L").save(tmp_path / "m.pgm")
    (tmp_path / "m.yaml").write_text("image: m.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    ros = read_ros_map(tmp_path / "m.yaml")
    # x = -1 + 0.5 col, y = 2 + 0.5 (rows from the bottom): (-0.9, 2.1) is the bottom-left pixel = row 3, col 0
    maze = ros.maze(start_xy=(-0.9, 2.1), goal_xy=(1.99, 3.99))
    assert (maze.start, maze.goal) == ((3, 0), (0, 5))
    assert ros.frame.xy((0, 5)) == (1.75, 3.75)
    with pytest.raises(MazeplanError, match=r"\(2, 1\) m is outside the map"):
        ros.maze(start_xy=(2.0, 1.0), goal_xy=(0.0, 3.0))


def test_rotated_origin(tmp_path):
    Image.fromarray(np.full((2, 4), 254, dtype=np.uint8), "L").save(tmp_path / "m.pgm")
    (tmp_path / "m.yaml").write_text(f"image: m.pgm\nresolution: 1.0\norigin: [10.0, 0.0, {np.pi / 2!r}]\n"
                                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    ros = read_ros_map(tmp_path / "m.yaml")
    # turned a quarter left: the map's x axis points along world y, its y axis along world -x
    x, y = ros.frame.xy((1, 3))  # bottom row, last column: local (3.5, 0.5)
    assert (x, y) == pytest.approx((9.5, 3.5))
    assert ros.frame.cell(9.5, 3.5) == (1, 3)


@pytest.mark.parametrize("seed", [0, 1])
def test_round_trip_through_a_written_map(tmp_path, seed):
    maze = multi_modal(rows=15, cols=17, seed=seed)
    save_maze(maze, tmp_path / "mm.yaml")
    assert (tmp_path / "mm.pgm").exists() and (tmp_path / "mm.terrain.png").exists()
    again = load_maze(tmp_path / "mm.yaml")
    assert again == maze


def test_round_trip_with_custom_terrain_and_png(tmp_path):
    maze = parse_text("%terrain mud m passable=true penalty=-3 slip=0.1\n%terrain lava L passable=false penalty=0 "
                      "slip=0\nS.m.\n.LL.\n.b.G\n")
    assert maze.legend.names == ("free", "wall", "speed_bump", "oil", "mud", "lava")
    write_ros_map(maze, tmp_path / "c.yaml", resolution=0.1, origin=(1.0, -2.0, 0.0), image_format="png")
    again = read_ros_map(tmp_path / "c.yaml").maze()
    assert again == maze
    # what ROS sees: impassable lava is occupied in the occupancy image
    with Image.open(tmp_path / "c.png") as img:
        grey = np.asarray(img)
    assert grey.tolist() == [[254, 254, 254, 254], [254, 0, 0, 254], [254, 254, 254, 254]]
