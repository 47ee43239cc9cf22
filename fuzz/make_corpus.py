#!/usr/bin/env python3
"""Builds the fuzz targets' seed corpora from files in the repository.

Usage: make_corpus.py SOURCE_DIR OUT_DIR

Writes OUT_DIR/<target>/<name> for every target of fuzz/CMakeLists.txt. The
seeds are the repository's own data (tests/data/real_maps, configs/,
docs/results/weights) put into each target's input layout (fuzz/*.cpp: the
separator lines that split one input into several files), plus a few small
inputs built here so that every format has a seed short enough to mutate
quickly. Standard library only; rewrites OUT_DIR/<target> on every run.
"""
import pathlib
import shutil
import sys

src = pathlib.Path(sys.argv[1])
out = pathlib.Path(sys.argv[2])
maps = src / "tests" / "data" / "real_maps"


def seeds(target, items):
    folder = out / target
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    for name, data in items:
        if isinstance(data, str):
            data = data.encode()
        (folder / name).write_bytes(data)


def read(path):
    return path.read_bytes()


# YAML configs, with and without a base file.
configs = sorted((src / "configs").rglob("*.yaml"))
config_items = []
for path in configs:
    text = path.read_text()
    name = path.relative_to(src / "configs").as_posix().replace("/", "_")
    base_line = next((l for l in text.splitlines() if l.startswith("base:")), None)
    if base_line:
        base = (path.parent / base_line.split(":", 1)[1].strip()).read_text()
        text = text.replace(base_line, "base: base.yaml") + "#--- base.yaml ---\n" + base
    config_items.append((name, text))
config_items.append(("anchors.yaml", "a: &x {b: 1, c: [1, 2]}\nd: *x\nbase: base.yaml\n"
                     "#--- base.yaml ---\nd: {b: ~}\ne: 'q'\n"))
seeds("fuzz_config", config_items)

override_items = [(n, t.split("#--- base.yaml ---")[0].replace("base: base.yaml\n", "") +
                   "#--- set ---\npolicy.lr=0.0005\npolicy.hidden=[32,32]\n"
                   "environment.sensor.patch_radius=~\ntraining.episodes=12\n")
                  for n, t in config_items[:4]]
override_items.append(("small.yaml", "seed: 1\npolicy: {plugin: double_bp_q}\n#--- set ---\n"
                       "seed=2\npolicy.plugin.x=1\na.b.c=[1,,2]\n=1\nx..y=3\n"))
seeds("fuzz_override", override_items)

seeds("fuzz_movingai_map", [(p.name, read(p)) for p in sorted((maps / "movingai").glob("*.map"))] +
      [("tiny.map", "type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n.@T\r\nGSW\r\n\r\n")])

scen_items = []
for scen in sorted((maps / "movingai").glob("*.scen")):
    stem = scen.name[:-len(".map.scen")] if scen.name.endswith(".map.scen") else \
        scen.name.split("-random-")[0]
    map_path = maps / "movingai" / (stem + ".map")
    lines = scen.read_bytes().splitlines(keepends=True)[:6]  # header and a few rows
    data = b"".join(lines)
    if map_path.exists():
        data += b"\n#--- map ---\n" + read(map_path)
    scen_items.append((scen.name, data))
scen_items.append(("tiny.scen", "version 1\n0\ttiny.map\t3\t2\t0\t0\t2\t1\t2.41421356\n"
                   "#--- map ---\ntype octile\nheight 2\nwidth 3\nmap\n...\n...\n"))
seeds("fuzz_movingai_scen", scen_items)

ros_items = []
for yaml in sorted((maps / "ros").rglob("*.yaml")):
    lines = yaml.read_text().splitlines()
    image = next(l for l in lines if l.startswith("image:")).split(":", 1)[1].strip()
    text = "\n".join("image: image.pgm" if l.startswith("image:") else l for l in lines) + "\n"
    ros_items.append((yaml.stem, text.encode() + b"#--- image.pgm ---\n" +
                      read(yaml.parent / image)))
ros_yaml = ("image: image.pgm\nresolution: 0.05\norigin: [-1.0, 2.5, 0]\nnegate: 1\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: scale\n#--- image.pgm ---\n")
ros_items.append(("plain16.yaml", ros_yaml + "P2\n# comment\n3 2\n65535\n0 32768 65535\n1 2 3\n"))
ros_items.append(("binary8.yaml", ros_yaml.encode() + b"P5 2 2 255\n" + bytes([0, 100, 205, 255])))
seeds("fuzz_ros_map", ros_items)

seeds("fuzz_ppm", [("thin.ppm", read(maps / "ompl" / "thin.ppm")),
                   ("plain.ppm", "P3\n# red start, green goal\n3 2\n255\n"
                                 "255 0 0  0 0 0  7 7 7\n0 0 0  0 255 0  255 255 255\n"),
                   ("binary16.ppm", b"P6 2 1 65535\n" + bytes([255, 255, 0, 0, 0, 0,
                                                               0, 0, 255, 255, 0, 0]))])

seeds("fuzz_ompl_text_grid", [("env1.txt", read(maps / "ompl" / "env1.txt")),
                              ("tiny.txt", "discretization(cells): 3 2\nend(cells): 2 1\n"
                                           "start(cells): 0 0\nenvironment:\n0 0\n0 1\n0 0\n")])

seeds("fuzz_rules_table", [("table1.csv", read(src / "configs" / "rules" / "table1.csv")),
                           ("small.csv", "# comment\r\nD_UL,D_U,D_UR,a1,a2,a3\r\n"
                                         "0,0,0,1,1,1\r\n1,2,3,0,1,0\r\n")])

weights = sorted((src / "docs" / "results" / "weights").glob("*.qpw"))
seeds("fuzz_weights", [(p.name, read(p)) for p in weights if p.stat().st_size < 16384])

# Crowd dumps: hand-built episodes (a success with a wall, a collision with a
# human, a success with a human replaced), in the format of docs/crowd.md, "Episode dumps, the verifier and
# pictures".
crowd_success = ('{"seed": 1, "outcome": "success", "path_length": 0.5, "crowd": {'
                 '"scenario": "circle_crossing", "dt": 0.25, "time_limit": 25.0, '
                 '"discomfort_distance": 0.2, "robot": {"radius": 0.3, "preferred_speed": 1.0, '
                 '"kinematics": "holonomic", "goal": [0.0, 0.5], "goal_tolerance": 0.3}, '
                 '"walls": [[2.0, -1.0, 3.0, 1.0]], "humans": [{"radius": 0.3, "model": "orca"}], '
                 '"robot_poses": [[0.0, 0.0, 1.5708], [0.0, 0.25, 1.5708], [0.0, 0.5, 1.5708]], '
                 '"robot_velocities": [[0.0, 1.0], [0.0, 1.0]], '
                 '"human_positions": [[1.5, 0.0], [1.5, 0.1], [1.5, 0.2]], "collision": null}}\n')
crowd_collision = crowd_success.replace('"success"', '"collision"').replace(
    '"collision": null', '"collision": {"with": "human", "index": 0}')
crowd_respawn = crowd_success.replace('"collision": null',
                                     '"collision": null, "human_respawns": [[2, 0, 1.5, 0.2]]')
seeds("fuzz_crowd_dump", [("success.jsonl", crowd_success),
                          ("two.jsonl", crowd_success + crowd_collision),
                          ("respawn.jsonl", crowd_respawn)])
