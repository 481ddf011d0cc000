#!/usr/bin/python3
"""The replay tools' videos have the frame count their input implies (ffprobe).

usage: /usr/bin/python3 tests/replay/check_video.py lcmlog EXE LOG OUT.mp4 LCM_PYTHON_DIR
       /usr/bin/python3 tests/replay/check_video.py gait EXE GAIT.json OUT_DIR
lcmlog: lcmlog_replay renders LOG's ground truth; expected frames, from the log's own
sim_time (decoded with the lcm-gen Python types): floor((t_last - t_first) * 30) + 1.
gait: gait_video renders the gait at 50 fps; expected floor((t_last - t_first) * 50) + 1,
and Figs. 3-5 are written beside the video. Exit 0 pass, 1 fail.
"""
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "tools", "scenario"))
import lcmlog  # noqa: E402


def frames_of(mp4):
    r = subprocess.run(["ffprobe", "-v", "error", "-select_streams", "v:0", "-count_frames",
                        "-show_entries", "stream=nb_read_frames,width,height", "-of", "json", mp4],
                       capture_output=True, text=True, check=True)
    s = json.loads(r.stdout)["streams"][0]
    return int(s["nb_read_frames"]), s["width"], s["height"]


def main(argv):
    if len(argv) > 1 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    kind, exe = argv[1], argv[2]
    if kind == "lcmlog":
        log, mp4, pydir = argv[3], argv[4], argv[5]
        sys.path.insert(0, pydir)
        from cosmos import sim_ground_truth_t  # noqa: E402
        ts = []
        chan = None
        for _ts, ch, data in lcmlog.events(log):
            if chan is None and ch.endswith("GROUND_TRUTH"):
                chan = ch
            if ch == chan:
                t = sim_ground_truth_t.decode(data).sim_time
                if not ts or t > ts[-1]:
                    ts.append(t)
        if len(ts) < 2:
            print("check_video: %s has no ground truth to replay" % log)
            return 1
        want = math.floor((ts[-1] - ts[0]) * 30 + 1e-9) + 1
        if os.path.exists(mp4):
            os.remove(mp4)
        cmd = [exe, log, "--out", mp4, "--fps", "30", "--size", "320x240"]
    else:
        gait, out = argv[3], argv[4]
        nodes = json.load(open(gait))["nodes"]
        want = math.floor((nodes[-1]["t"] - nodes[0]["t"]) * 50 + 1e-9) + 1
        name = os.path.splitext(os.path.basename(gait))[0]
        mp4 = os.path.join(out, name + ".mp4")
        figs = [os.path.join(out, "%s_%s.png" % (name, f))
                for f in ("fig3_foot", "fig4_cog", "fig5_joints")]
        for f in [mp4] + figs:
            if os.path.exists(f):
                os.remove(f)
        cmd = [exe, gait, "--out", out, "--fps", "50", "--size", "320x240"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=240)
    sys.stdout.write(r.stdout + r.stderr)
    if r.returncode != 0:
        print("check_video: %s exited %d" % (os.path.basename(exe), r.returncode))
        return 1
    got, w, h = frames_of(mp4)
    print("check_video: %s: %d frames %dx%d, expected %d" % (mp4, got, w, h, want))
    ok = got == want and (w, h) == (320, 240)
    if kind == "gait":
        missing = [f for f in figs if not os.path.getsize(f) if os.path.exists(f)] + \
                  [f for f in figs if not os.path.exists(f)]
        if missing:
            print("check_video: figures missing or empty: %s" % missing)
            ok = False
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
