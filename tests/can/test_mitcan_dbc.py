#!/usr/bin/python3
"""rt_control/can/mitcan.dbc against the C codec: every frame mitcan_frames prints
(packed by mitcan.c) is decoded with cantools from the DBC and must give the C decode
(mitcan_unpack_cmd / mitcan_parse_reply) to 1e-9; the DBC's scales must be the codec's
range table, so encoding the C decode with cantools gives the same bytes back.

usage: /usr/bin/python3 tests/can/test_mitcan_dbc.py MITCAN_FRAMES_EXE DBC
Exit: 0 pass, 1 mismatch, 77 cantools missing (ctest SKIP; scripts/setup.sh installs it).
"""
import subprocess
import sys


def main(argv):
    if len(argv) > 1 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        import cantools
    except ImportError:
        print("test_mitcan_dbc: SKIP: cantools is not installed for %s "
              "(pip install --break-system-packages cantools; scripts/setup.sh does it)"
              % sys.executable)
        return 77
    db = cantools.database.load_file(argv[2])
    out = subprocess.run([argv[1], "300"], check=True, capture_output=True, text=True).stdout
    names = {"cmd": ("P_DES", "V_DES", "KP", "KD", "T_FF"), "reply": ("MOTOR_ID", "P", "V", "T")}
    n = {"cmd": 0, "reply": 0}
    worst = 0.0
    bad = 0
    for line in out.splitlines():
        kind, canid, hexdata, *vals = line.split()
        data = bytes.fromhex(hexdata)
        msg = db.get_message_by_frame_id(int(canid))
        if msg.length != len(data):
            print("length mismatch: %s is %d bytes in the DBC, %d from the codec"
                  % (msg.name, msg.length, len(data)))
            bad += 1
            continue
        dec = msg.decode(data, decode_choices=False, scaling=True)
        for name, c in zip(names[kind], map(float, vals)):
            err = abs(dec[name] - c)
            worst = max(worst, err)
            if err > 1e-9:
                print("%s %s %s: DBC %r, C %r" % (kind, hexdata, name, dec[name], c))
                bad += 1
        back = msg.encode(dec, scaling=True, strict=False)
        if back != data:
            print("re-encode of %s gives %s" % (hexdata, back.hex()))
            bad += 1
        n[kind] += 1
    print("test_mitcan_dbc: %d command and %d reply frames decoded with cantools %s; "
          "largest |DBC - C| %.3g; %d mismatches" % (n["cmd"], n["reply"], cantools.__version__,
                                                    worst, bad))
    return 1 if bad or not n["cmd"] or not n["reply"] else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
