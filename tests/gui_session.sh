#!/bin/sh
# Runs inside xvfb-run (tests/test_gui.cpp): opens `dronesim gui`, records a session driven by
# synthetic input (xdotool): a click in the 3D view, a shift-click waypoint, pause and resume,
# a wheel zoom and a right-drag orbit, then a click made with the moved camera, and Esc.
# Keys and buttons are held for a while: ImGui 1.86 misses a press and release in one frame.
# Usage: gui_session.sh DRONESIM SCENE RECORDING OUT_DIR
set -eu
bin=$1 scene=$2 rec=$3 out=$4
"$bin" gui "$scene" --size 1024x640 --max-frames 3000 --record "$rec" --out "$out" &
pid=$!
xdotool search --sync --name "dronesim" >/dev/null
sleep 1.5
hold() { xdotool mousedown "$1"; sleep 0.15; xdotool mouseup "$1"; sleep 0.3; }
key() { xdotool keydown "$1"; sleep 0.15; xdotool keyup "$1"; sleep 0.3; }
xdotool mousemove 520 330; sleep 0.3; hold 1
xdotool keydown shift; xdotool mousemove 600 300; sleep 0.3; hold 1; xdotool keyup shift
key space; sleep 0.5; key space
xdotool mousemove 300 300; sleep 0.2; hold 4
xdotool mousedown 3; for x in 310 320 330 340; do xdotool mousemove $x 300; sleep 0.08; done; xdotool mouseup 3; sleep 0.3
xdotool mousemove 470 420; sleep 0.3; hold 1
sleep 1; key Escape  # quits (the recording gets its end line); --max-frames is only a safety net
wait "$pid"
