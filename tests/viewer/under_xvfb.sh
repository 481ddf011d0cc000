#!/usr/bin/env bash
# Runs a program that needs a display under a private Xvfb server.
#   tests/viewer/under_xvfb.sh --running S OUT_DIR -- CMD ARGS...
#       pass if CMD is still running after S seconds (then it is stopped): a viewer that
#       opened and did not exit with an error; a screenshot (ffmpeg x11grab) is saved
#       as OUT_DIR/screen.png at S seconds
#   tests/viewer/under_xvfb.sh --exits S OUT_DIR -- CMD ARGS...
#       pass if CMD exits 0 within S seconds
# Exit: 0 pass, 1 fail, 77 skipped (no Xvfb, Xvfb cannot start, or CMD not installed),
# with the reason on stdout.
set -uo pipefail
if [ "${1:-}" = "--help" ] || [ "$#" -lt 5 ] || [ "${4:-}" != "--" ]; then
  echo "usage: tests/viewer/under_xvfb.sh --running|--exits SECONDS OUT_DIR -- CMD ARGS..."
  [ "${1:-}" = "--help" ] && exit 0 || exit 2
fi
mode="$1"
secs="$2"
out="$3"
shift 4
name="$(basename "$1")"
mkdir -p "$out"
for p in Xvfb "$1"; do
  if ! command -v "$p" > /dev/null; then
    echo "under_xvfb: SKIPPED: $p is not installed (Debian xvfb, libmujoco-samples; scripts/setup.sh)"
    exit 77
  fi
done

# Xvfb picks a free display and writes its number on the descriptor it is given.
exec 3< <(Xvfb -displayfd 1 -screen 0 1280x800x24 -nolisten tcp 2> "$out/xvfb.log" & echo "pid $!")
read -r _ xpid <&3
disp=""
read -r -t 10 disp <&3 || true
pid=""
cleanup() {
  [ -n "$pid" ] && kill "$pid" 2> /dev/null
  kill "$xpid" 2> /dev/null
  wait 2> /dev/null
}
trap cleanup EXIT
if [ -z "$disp" ]; then
  echo "under_xvfb: SKIPPED: Xvfb could not start: $(tail -n 3 "$out/xvfb.log" | tr '\n' ' ')"
  exit 77
fi
export DISPLAY=":$disp"
"$@" > "$out/$name.log" 2>&1 &
pid=$!

shot() {
  if command -v ffmpeg > /dev/null &&
     ffmpeg -loglevel error -y -f x11grab -video_size 1280x800 -i "$DISPLAY" -frames:v 1 \
            "$out/screen.png" 2> "$out/screenshot.log"; then
    echo "$out/screen.png"
  else
    echo "not taken"
  fi
}

if [ "$mode" = "--running" ]; then
  sleep "$secs"
  if ! kill -0 "$pid" 2> /dev/null; then
    wait "$pid"
    rc=$?
    pid=""
    echo "under_xvfb: FAIL: $name exited (status $rc) within $secs s:"
    cat "$out/$name.log"
    exit 1
  fi
  echo "under_xvfb: ok: $name ran $secs s on Xvfb $DISPLAY; screenshot: $(shot)"
  exit 0
fi

for ((i = 0; i < secs * 10; ++i)); do
  kill -0 "$pid" 2> /dev/null || break
  sleep 0.1
done
if kill -0 "$pid" 2> /dev/null; then
  echo "under_xvfb: FAIL: $name still running after $secs s"
  cat "$out/$name.log"
  exit 1
fi
wait "$pid"
rc=$?
pid=""
cat "$out/$name.log"
if [ "$rc" -ne 0 ]; then
  echo "under_xvfb: FAIL: $name exited with status $rc"
  exit 1
fi
echo "under_xvfb: ok: $name exited 0 on Xvfb $DISPLAY"
