"""Draws lab.pgm and lab.terrain.png with Pillow alone (no mazeplan code), as a map_saver-style map.

Run from this folder: python draw_lab.py. The image is 80 x 50 pixels of 0.05 m; map_saver's grey
levels: 254 free, 0 occupied, 205 unknown.
"""

from PIL import Image, ImageDraw

W, H = 80, 50
FREE, OCCUPIED, UNKNOWN = 254, 0, 205



def main() -> None:
    """Write lab.pgm and lab.terrain.png into the current folder."""
    img = Image.new("L", (W, H), UNKNOWN)  # not scanned outside the building
    d = ImageDraw.Draw(img)
    d.rectangle([2, 2, 77, 47], fill=OCCUPIED)  # outer walls, 2 px thick
    d.rectangle([4, 4, 75, 45], fill=FREE)
    d.rectangle([40, 4, 41, 35], fill=OCCUPIED)  # inner wall with a doorway at rows 36..45
    d.rectangle([15, 15, 22, 25], fill=OCCUPIED)  # a box in the left room
    d.rectangle([55, 10, 65, 20], fill=UNKNOWN)  # a patch the robot never saw
    d.point([(10, 10), (11, 10)], fill=150)  # faint marks: occupancy 0.41, between the thresholds
    img.save("lab.pgm")
    layer = Image.new("RGBA", (W, H), (0, 0, 0, 0))
    ImageDraw.Draw(layer).rectangle([48, 4, 49, 45], fill=(0xFF, 0x8C, 0x00, 255))  # a speed bump across the room
    layer.save("lab.terrain.png")


if __name__ == "__main__":  # the test suite imports this file for doctests: drawing only when run
    main()
