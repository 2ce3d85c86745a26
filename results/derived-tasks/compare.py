"""Derived vs hand-made (thesis) tasks of the six thesis arms.

Reads the JSON summaries `armgym task derive` wrote (one `<robot>.json` per arm, the last
line of its stdout) and the robot files' own `[tasks.e1]` / `[tasks.e2]`, and prints a
Markdown table: volumes, the overlap of the boxes (intersection over the hand-made box's
volume, and intersection over union), the derived figures (straight-line success, E2 hit
share and detour success) and the time the derivation took.

    python3 results/derived-tasks/compare.py results/derived-tasks
"""

import json
import pathlib
import sys
import tomllib

ROBOTS = ["ur3", "irb120", "irb120_linear", "irb14000_left", "irb14000_right", "epson_ls3"]


def box(center, size):
    return [(c - s / 2, c + s / 2) for c, s in zip(center, size)]


def vol(b):
    v = 1.0
    for lo, hi in b:
        v *= max(0.0, hi - lo)
    return v


def inter(a, b):
    return [(max(a0, b0), min(a1, b1)) for (a0, a1), (b0, b1) in zip(a, b)]


def main(folder):
    folder = pathlib.Path(folder)
    root = folder.parent.parent
    rows = []
    for r in ROBOTS:
        j = json.loads((folder / f"{r}.json").read_text())
        hand = tomllib.loads((root / "robots" / f"{r}.toml").read_text())["tasks"]
        for t in j["tasks"]:
            name = t["name"]
            h = hand[name]["target"]
            hb = box(h["center"], h["size"])
            db = box(*t["target"])
            i = vol(inter(hb, db))
            u = vol(hb) + vol(db) - i
            extra = ""
            if name == "e2":
                c, rad = t["obstacle"]
                ho = hand[name]["obstacle"]
                extra = (
                    f"{100 * t['obstacle_hit_share']:.1f} % | {100 * t['detour_success']:.1f} % | "
                    f"r {rad * 1000:.1f} mm (thesis {ho['radius'] * 1000:.1f} mm)"
                )
            else:
                extra = "– | – | –"
            rows.append(
                f"| {r} | {name} | {vol(hb) * 1e3:.2f} | {vol(db) * 1e3:.2f} | "
                f"{vol(db) / vol(hb):.2f} | {100 * i / vol(hb):.0f} % | {i / u:.2f} | "
                f"{100 * t['straight_success']:.1f} % | {extra} | {j['seconds']:.2f} |"
            )
        if j.get("e2_error"):
            rows.append(f"| {r} | e2 | – | – | – | – | – | – | not derived: {j['e2_error']} | | | {j['seconds']:.2f} |")
    print(
        "| arm | task | hand-made target [dm³] | derived target [dm³] | ratio | overlap "
        "(of hand-made) | IoU | straight-line success | E2 hit share | E2 detour success "
        "| sphere | derive time [s] |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for row in rows:
        print(row)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results/derived-tasks")
