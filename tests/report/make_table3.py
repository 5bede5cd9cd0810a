"""Writes a scripts/rea-table3.sh-shaped folder for the report test: table3.csv with the 16
combinations of the mods (figures of one real run, scaled per combination, rounded to 0.1 mm as
the script does) and mods-1234/summary.json (the real run's summary, so the report takes its
unrounded figures from it).
  make_table3.py RUN_DIR OUT_DIR"""
import json
import os
import shutil
import sys

run, out = sys.argv[1], sys.argv[2]
os.makedirs(os.path.join(out, "mods-1234"), exist_ok=True)
shutil.copy(os.path.join(run, "summary.json"), os.path.join(out, "mods-1234", "summary.json"))
with open(os.path.join(run, "summary.json"), encoding="utf-8") as f:
    s = json.load(f)
groups = ["pelvis", "thigh", "shank", "foot", "hindfoot", "arm", "trunk", "leg", "all"]
combos = ["none", "1", "2", "3", "4", "12", "13", "14", "23", "24", "34", "123", "124", "134", "234", "1234"]
with open(os.path.join(out, "table3.csv"), "w") as f:
    f.write("mods," + ",".join(groups) + ",residual_force_N,residual_moment_Nm,iterations,time_s\n")
    for k, m in enumerate(combos):
        factor = 1.0 if m == "1234" else 1.0 + 0.15 * (len(combos) - k)
        vals = ",".join(f"{s['rms_mm'][g] * factor:.1f}" for g in groups)
        f.write(f"{m},{vals},{s['residual_max_force_N']},{s['residual_max_moment_Nm']},"
                f"{s['iterations']},{s['wall_time_s']}\n")
