"""Checks a trace's commands and real reactions (execute -o, converted to JSON) against the damper.

    check_trace_reaction.py TRACE_JSON TASK_TXTPB MOTION

Where M stands still in contact (the real pose the same over the last three periods, and the same
command over the last two) with the orientation held, the reaction balances the command in
translation: R = -B v, B the task's damping (default 1 N*s/mm). Prints how many periods of MOTION
are in contact, that check, and how far MOTION moved M down (real y) in contact before it left the
face (its last period out of contact).
"""

import json
import re
import sys

TOLERANCE_N = 0.01
STILL_MM = 1e-9


def damping(task_path):
    text = open(task_path).read()
    values = [float(v) for v in re.findall(r"^\s*damping:\s*([-0-9.eE+]+)", text, re.M)]
    return values[:2] if len(values) >= 2 else [1.0, 1.0]


def main():
    trace = json.load(open(sys.argv[1]))
    b = damping(sys.argv[2])
    motion = int(sys.argv[3])
    samples = trace["series"][0]["samples"]
    get = lambda s, k: float(s.get(k, 0.0))
    pose = lambda s: (get(s, "real_x_mm"), get(s, "real_y_mm"), get(s, "real_phi_rad"))
    command = lambda s: (get(s, "cmd_vx_mm_s"), get(s, "cmd_vy_mm_s"), get(s, "cmd_omega_rad_s"))
    still, worst = 0, 0.0
    for k in range(2, len(samples)):
        s, p, q = samples[k], samples[k - 1], samples[k - 2]
        if int(s.get("real_contacts", 0)) == 0 or command(s) != command(p) or command(s)[2] != 0:
            continue
        if max(abs(a - c) for a, c in zip(pose(s), pose(p))) > STILL_MM:
            continue
        if max(abs(a - c) for a, c in zip(pose(p), pose(q))) > STILL_MM:
            continue
        still += 1
        for d, (rk, vk) in enumerate((("real_fx_n", "cmd_vx_mm_s"), ("real_fy_n", "cmd_vy_mm_s"))):
            worst = max(worst, abs(get(s, rk) + b[d] * get(s, vk)))
    in_contact = [s for s in samples if int(s.get("motion", 0)) == motion and int(s.get("real_contacts", 0)) > 0]
    print(f"motion {motion}: {len(in_contact)} periods in contact")
    if still == 0:
        sys.exit("no period at rest in contact")
    if worst > TOLERANCE_N:
        sys.exit(f"at rest in contact: |R + B v| up to {worst} N over {still} periods")
    print(f"at rest in contact: R = -B v within {TOLERANCE_N} N ({still} periods)")
    if not in_contact:
        sys.exit(f"motion {motion} never in contact")
    last = [s for s in samples if int(s.get("motion", 0)) == motion][-1]
    if int(last.get("real_contacts", 0)) > 0:
        sys.exit(f"motion {motion} ends in contact")
    down = get(in_contact[0], "real_y_mm") - get(in_contact[-1], "real_y_mm")
    if down <= 0:
        sys.exit(f"motion {motion} did not move down the face in contact: {down} mm")
    print(f"motion {motion} slides down the face and leaves it: {down:.3f} mm")


if __name__ == "__main__":
    main()
