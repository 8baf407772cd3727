#!/usr/bin/python3
"""The paper's standard algorithm, s = sum(theta * r), as an external TunnelSim estimator.

Protocol 1 (docs/external_estimators.md): the harness writes a greeting, one `option KEY VALUE`
line per option, a `columns ...` line naming the log's columns, then one comma-separated row per
readout, and waits for one answer line per row: the distance so far (m). Debian's python3 and its
standard library only.

Options, with the built-in `standard`'s defaults: range_scale 1.07, range_offset_cm -100,
axis norm|x|y, gyro_compensation false.
"""
import math
import sys


def read_header(stream):
    greeting = stream.readline().split()
    if greeting[:2] != ["tunnelsim-estimator", "1"]:
        sys.exit(f"standard.py: expected protocol 1, got {' '.join(greeting)!r}")
    options = {}
    for line in stream:
        word, _, rest = line.rstrip("\n").partition(" ")
        if word == "columns":
            return options, rest.split(",")
        if word != "option":
            sys.exit(f"standard.py: expected 'option' or 'columns', got {line!r}")
        key, _, value = rest.partition(" ")
        options[key] = value
    sys.exit("standard.py: the header ended before its columns")


def main():
    stdin, stdout = sys.stdin, sys.stdout
    options, columns = read_header(stdin)
    scale = float(options.get("range_scale", "1.07"))
    offset_cm = float(options.get("range_offset_cm", "-100"))
    axis = options.get("axis", "norm")
    derotate = options.get("gyro_compensation", "false") == "true"
    col = {name: i for i, name in enumerate(columns)}
    fx, fy = col["pixel_flow_x_integral_rad"], col["pixel_flow_y_integral_rad"]
    gx, gy = col["gyro_x_rate_integral_rad"], col["gyro_y_rate_integral_rad"]
    raw = col["range_raw_cm"]

    range_m = 0.0
    distance_m = 0.0
    for line in stdin:
        v = line.rstrip("\n").split(",")
        x, y = float(v[fx]), float(v[fy])
        if derotate:
            x -= float(v[gx])
            y -= float(v[gy])
        theta = abs(x) if axis == "x" else abs(y) if axis == "y" else math.sqrt(x * x + y * y)
        # 0 is the Lidar Lite's "no return"; a raw value that calibrates to no range keeps the last.
        raw_cm = int(v[raw])
        r = (scale * raw_cm + offset_cm) / 100.0
        if raw_cm > 0 and r > 0:
            range_m = r
        distance_m += theta * range_m
        stdout.write(f"{distance_m!r}\n")
        stdout.flush()


if __name__ == "__main__":
    main()
