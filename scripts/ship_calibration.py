#!/usr/bin/env python3
"""Copy a calibrated model into the shipped configs that share it.

  scripts/ship_calibration.py CALIBRATED.json

CALIBRATED.json is the calibrate tool's output (OUT/calibrated.json). Its
"model" replaces that of every config listed below; a variant keeps the
keys that make it a variant (the damage-only reading keeps its law paths
off). Protocols, packings and run settings are left as they are, so the
same parameters run on every sample and protocol (docs/RESULTS.md).
"""
import json
import sys
from pathlib import Path

CONFIGS = Path(__file__).resolve().parent.parent / "examples" / "configs"
# config -> bond keys it keeps (per bond phase), because they define it.
SHARED = {
    "calibration_start.json": (),
    "monotonic_default.json": (),
    "cyclic_default.json": (),
    "monotonic_75x150.json": (),
    "cyclic_75x150.json": (),
    "repeated_cycles.json": (),
    "tension_compression.json": (),
    "cyclic_damage_only.json": ("compression_elastic_limit", "compression_plastic_fraction",
                                "crack_faces", "residual_compaction", "tension_residual_opening"),
}


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    model = json.load(open(sys.argv[1]))["model"]
    for name, kept in SHARED.items():
        path = CONFIGS / name
        config = json.load(open(path))
        new = json.loads(json.dumps(model))
        for phase in ("mortar", "itz"):
            for key in kept:
                new[phase][key] = config["model"][phase][key]
        config["model"] = new
        path.write_text(json.dumps(config, indent=2) + "\n")
        print("wrote", path.relative_to(CONFIGS.parent.parent))


if __name__ == "__main__":
    main()
