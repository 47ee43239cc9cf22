#!/usr/bin/env python3
"""Writes map_circular.pgm beside this script: the image that navigation2's
map_circular.yaml (nav2_system_tests/maps, committed here byte for byte)
names. The original image is binary and could not be fetched, so this
stand-in is generated, with the same size (384 x 384), the same header
layout (P5, 8-bit) and the three map_saver gray levels: 254 free, 0
occupied, 205 unknown. Geometry (world frame of the YAML: origin
(-10, -10) m, 0.05 m per pixel): a circular room of radius 8 m around the
world origin with a 0.2 m wall, unknown space outside it, a pillar of
radius 1 m in the centre and four of radius 0.5 m at 4 m on the axes.
Deterministic; standard library only. Usage: python3 make_map_circular_pgm.py
"""
import math
import os

SIZE, RES, ORIGIN = 384, 0.05, -10.0
ROOM, WALL = 8.0, 0.2
PILLARS = [(0.0, 0.0, 1.0), (4.0, 0.0, 0.5), (-4.0, 0.0, 0.5), (0.0, 4.0, 0.5), (0.0, -4.0, 0.5)]


def gray(x, y):
    r = math.hypot(x, y)
    if r > ROOM + WALL:
        return 205
    if r > ROOM:
        return 0
    for px, py, pr in PILLARS:
        if math.hypot(x - px, y - py) <= pr:
            return 0
    return 254


def main():
    pixels = bytearray()
    for row in range(SIZE):  # row 0 is the top of the map
        y = ORIGIN + (SIZE - row - 0.5) * RES
        for col in range(SIZE):
            pixels.append(gray(ORIGIN + (col + 0.5) * RES, y))
    header = b"P5\n# CREATOR: make_map_circular_pgm.py 0.050 m/pix\n%d %d\n255\n" % (SIZE, SIZE)
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "map_circular.pgm")
    with open(path, "wb") as f:
        f.write(header + bytes(pixels))


if __name__ == "__main__":
    main()
